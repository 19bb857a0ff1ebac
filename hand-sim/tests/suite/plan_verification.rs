//! Plan verification: the chosen plan's placement holds the object when
//! the protocol is run again from it, its displacement is the least of the
//! rollouts that held, perturbed rollouts are the bench's jittered trials
//! drawn from the verifier's seed and count into the choice, and bad input
//! is named.

use hand_sim::grasp::{run_grasp_trial, GraspConfig};
use hand_sim::grasp_bench::randomised_trial_from;
use hand_sim::plan::{verified_placement, PlanOptions, PlanVerification, DEFAULT_SQUEEZE};
use hand_sim::{builtin_objects, SimError};

#[test]
fn the_verified_fragile_box_plan_of_the_modular_hand_holds_in_the_nominal_trial() {
    let hand = hand_kinematics::builtin::modular_hand().unwrap();
    let object = builtin_objects::by_name("fragile-box").unwrap();
    let protocol = {
        let mut c = GraspConfig::default();
        c.record_every = usize::MAX;
        c
    };
    let verification = PlanVerification::new(5, protocol.clone());
    let verified =
        verified_placement(&hand, &object, &PlanOptions::default(), &verification).unwrap();
    // Each of the 5 plans once or, with the PD halved for its step, at two
    // squeezes.
    let ranks: Vec<usize> = verified.rollouts.iter().map(|r| r.rank).collect();
    assert!((5..=10).contains(&ranks.len()), "{ranks:?}");
    assert!((0..5).all(|rank| ranks.contains(&rank)), "{ranks:?}");
    let squeezes = |wider: bool| {
        verified
            .rollouts
            .iter()
            .any(|r| (r.squeeze > DEFAULT_SQUEEZE) == wider)
    };
    assert!(squeezes(true) && squeezes(false), "{:?}", verified.rollouts);
    let chosen = &verified.rollouts[verified.chosen];
    assert!(chosen.held, "{:?}", verified.rollouts);
    let least = verified
        .rollouts
        .iter()
        .filter(|r| r.held)
        .map(|r| r.displacement)
        .fold(f64::INFINITY, f64::min);
    assert_eq!(chosen.displacement, least);
    // The protocol run again from the chosen placement: the same hold.
    let outcome = run_grasp_trial(&hand, &object, &verified.placement, &protocol).unwrap();
    assert!(outcome.held, "{outcome:?}");
    assert_eq!(outcome.displacement, chosen.displacement);
}

#[test]
fn perturbed_rollouts_are_jittered_trials_from_the_verifiers_seed_and_count_into_the_choice() {
    let hand = hand_kinematics::builtin::modular_hand().unwrap();
    let object = builtin_objects::by_name("rubber-ball").unwrap();
    let protocol = {
        let mut c = GraspConfig::default();
        c.record_every = usize::MAX;
        c
    };
    let seed = 11;
    let verification = PlanVerification::new(2, protocol.clone()).with_perturbations(1, seed);
    let verified =
        verified_placement(&hand, &object, &PlanOptions::default(), &verification).unwrap();
    assert!((2..=4).contains(&verified.rollouts.len()));
    let chosen = &verified.rollouts[verified.chosen];
    // The choice: the most rollouts held, then the least mean displacement.
    for r in &verified.rollouts {
        assert!(r.perturbed_held <= 1);
        assert!(
            r.held_count() < chosen.held_count()
                || (r.held_count() == chosen.held_count()
                    && r.mean_displacement >= chosen.mean_displacement),
            "{:?}",
            verified.rollouts
        );
    }
    // The chosen plan's perturbed rollout is the bench's jittered trial 0 of
    // its placement under the verifier's seed.
    let nominal = run_grasp_trial(&hand, &object, &verified.placement, &protocol).unwrap();
    let perturbed =
        randomised_trial_from(&hand, &object, &verified.placement, &protocol, seed, 0).unwrap();
    assert_eq!(chosen.perturbed_held, perturbed.held as usize);
    assert_eq!(chosen.held, nominal.held);
    let mean = 0.5 * (nominal.displacement + perturbed.displacement);
    assert!(
        (chosen.mean_displacement - mean).abs() < 1e-12,
        "{chosen:?}"
    );
    // A jittered trial is not the nominal one.
    assert_ne!(perturbed.displacement, nominal.displacement);
}

#[test]
fn zero_verification_candidates_are_named() {
    let hand = hand_kinematics::builtin::modular_hand().unwrap();
    let object = builtin_objects::by_name("rubber-ball").unwrap();
    let verification = PlanVerification::new(0, GraspConfig::default());
    let error =
        verified_placement(&hand, &object, &PlanOptions::default(), &verification).unwrap_err();
    assert!(matches!(error, SimError::InvalidGrasp { .. }));
    assert!(
        error.to_string().contains("verification candidates"),
        "{error}"
    );
}

/// The flexion coordinates of the plan's pre-shape fingers whose closed
/// posture lies short of their closing limit: (coordinate, δ = closed − q
/// along the closing direction).
fn unclamped_squeezes(
    hand: &hand_kinematics::Model,
    plan: &hand_sim::plan::GraspPlan,
    placement: &hand_sim::grasp::GraspPlacement,
) -> Vec<(usize, f64)> {
    let default = hand_sim::grasp::GraspPlacement::new(
        hand,
        &builtin_objects::by_name("metal-tool").unwrap(),
    )
    .unwrap();
    let mut squeezes = Vec::new();
    for name in &plan.fingers {
        let finger = hand.fingers().iter().find(|f| &f.name == name).unwrap();
        for &c in &finger.coordinates {
            if !default.flexion[c] {
                continue;
            }
            let sign = (default.closed[c] - default.open[c]).signum();
            let delta = sign * (placement.closed[c] - plan.q[c]);
            if sign * (default.closed[c] - placement.closed[c]) > 1e-9 {
                squeezes.push((c, delta));
            }
        }
    }
    squeezes
}

#[test]
fn a_planned_squeeze_presses_with_the_configured_stiffness_whatever_the_halving_for_stability() {
    use hand_sim::plan::plan_grasps;
    let hand = hand_kinematics::builtin::modular_hand().unwrap();
    let object = builtin_objects::by_name("metal-tool").unwrap();
    let plans = plan_grasps(&hand, &object, &PlanOptions::default()).unwrap();
    let short = {
        let mut c = GraspConfig::default();
        c.close_duration = 0.01;
        c.hold_duration = 0.0;
        c.push_duration = 1e-3;
        c.record_every = usize::MAX;
        c
    };
    for controller in [
        hand_sim::grasp::GraspController::Pd,
        hand_sim::grasp::GraspController::CurrentFeedback,
    ] {
        let config = {
            let mut c = short.clone();
            c.controller = controller;
            c
        };
        let mut checked = 0;
        for plan in &plans.plans {
            let placement = plan.protocol_placement(&hand, &object, &config).unwrap();
            let law_stiffness = run_grasp_trial(&hand, &object, &placement, &config)
                .unwrap()
                .stiffness
                .unwrap();
            for (c, delta) in unclamped_squeezes(&hand, plan, &placement) {
                checked += 1;
                // K_p,law δ = K_p · DEFAULT_SQUEEZE on every unclamped coordinate.
                let torque = law_stiffness * delta;
                let expected = config.stiffness * DEFAULT_SQUEEZE;
                assert!(
                (torque - expected).abs() < 1e-9,
                "{controller:?} q{c}: K_p,law {law_stiffness} · δ {delta} = {torque}, expected {expected}"
            );
            }
            if controller == hand_sim::grasp::GraspController::Pd {
                // The modular hand's PD is halved for its 1 ms step: the
                // squeeze is wider than the default one.
                assert!(law_stiffness < config.stiffness);
            }
        }
        assert!(checked > 0, "{controller:?}: every squeeze at its limit");
    }
}
