//! Plan verification: the chosen plan's placement holds the object when
//! the protocol is run again from it, its displacement is the least of the
//! rollouts that held, perturbed rollouts are the bench's jittered trials
//! drawn from the verifier's seed and count into the choice, and bad input
//! is named.

use hand_sim::grasp::{run_grasp, GraspConfig};
use hand_sim::grasp_bench::randomised_trial_from;
use hand_sim::plan::{verified_placement, PlanOptions, PlanVerification};
use hand_sim::{builtin_objects, SimError};

#[test]
fn the_verified_fragile_box_plan_of_the_modular_hand_holds_in_the_nominal_trial() {
    let hand = hand_kinematics::builtin::modular_hand().unwrap();
    let object = builtin_objects::by_name("fragile-box").unwrap();
    let protocol = GraspConfig {
        record_every: usize::MAX,
        ..GraspConfig::default()
    };
    let verification = PlanVerification::new(5, protocol.clone());
    let verified =
        verified_placement(&hand, &object, &PlanOptions::default(), &verification).unwrap();
    assert_eq!(verified.rollouts.len(), 5);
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
    let outcome = run_grasp(&hand, &object, &verified.placement, &protocol).unwrap();
    assert!(outcome.held, "{outcome:?}");
    assert_eq!(outcome.displacement, chosen.displacement);
}

#[test]
fn perturbed_rollouts_are_jittered_trials_from_the_verifiers_seed_and_count_into_the_choice() {
    let hand = hand_kinematics::builtin::modular_hand().unwrap();
    let object = builtin_objects::by_name("rubber-ball").unwrap();
    let protocol = GraspConfig {
        record_every: usize::MAX,
        ..GraspConfig::default()
    };
    let seed = 11;
    let verification = PlanVerification::new(2, protocol.clone()).with_perturbations(1, seed);
    let verified =
        verified_placement(&hand, &object, &PlanOptions::default(), &verification).unwrap();
    assert_eq!(verified.rollouts.len(), 2);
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
    let nominal = run_grasp(&hand, &object, &verified.placement, &protocol).unwrap();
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
