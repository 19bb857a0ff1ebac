//! BFGS and L-BFGS on the Rosenbrock function and on a validation-monitored
//! problem.

use hand_nn::{bfgs, lbfgs, OptimOptions, StopCriteria, StopReason};
use nalgebra::DVector;

/// Extended Rosenbrock C(x) = Σᵢ 100 (x_{i+1} − xᵢ²)² + (1 − xᵢ)², minimum 0
/// at x = (1, …, 1).
fn rosenbrock(x: &DVector<f64>, g: &mut DVector<f64>) -> f64 {
    g.fill(0.0);
    let mut c = 0.0;
    for i in 0..x.len() - 1 {
        let a = x[i + 1] - x[i] * x[i];
        let b = 1.0 - x[i];
        c += 100.0 * a * a + b * b;
        g[i] += -400.0 * a * x[i] - 2.0 * b;
        g[i + 1] += 200.0 * a;
    }
    c
}

fn tight() -> OptimOptions {
    {
        let mut options = OptimOptions::default();
        options.stop = StopCriteria {
            max_epochs: 10_000,
            min_grad: 1e-10,
            ..Default::default()
        };
        options
    }
}

#[test]
fn bfgs_minimises_rosenbrock_to_1e_8() {
    let x0 = DVector::from_vec(vec![-1.2, 1.0]);
    let r = bfgs(&mut rosenbrock, &x0, &tight(), None).unwrap();
    let err = (&r.x - DVector::from_element(2, 1.0)).norm();
    assert!(err < 1e-8, "‖x − x*‖ = {err:e}, {:?}", r.stop_reason);
    assert!(r.cost < 1e-16, "C = {:e}", r.cost);
    assert_eq!(r.stop_reason, StopReason::MinGradient);
    assert!(r.epochs < 100, "{} epochs", r.epochs);
    println!(
        "BFGS Rosenbrock-2: {} epochs, {} evaluations, C = {:e}",
        r.epochs, r.evaluations, r.cost
    );
}

#[test]
fn lbfgs_minimises_rosenbrock_to_1e_8() {
    for n in [2usize, 20] {
        let mut x0 = DVector::from_element(n, 1.0);
        for i in (0..n).step_by(2) {
            x0[i] = -1.2;
        }
        let r = lbfgs(&mut rosenbrock, &x0, 10, &tight(), None).unwrap();
        let err = (&r.x - DVector::from_element(n, 1.0)).norm();
        assert!(
            err < 1e-8,
            "n = {n}: ‖x − x*‖ = {err:e}, {:?}",
            r.stop_reason
        );
        assert!(r.cost < 1e-16, "n = {n}: C = {:e}", r.cost);
        println!(
            "L-BFGS Rosenbrock-{n}: {} epochs, {} evaluations",
            r.epochs, r.evaluations
        );
    }
}

#[test]
fn history_is_monotone_and_stops_on_epoch_limit() {
    let mut options = OptimOptions::default();
    options.stop = StopCriteria {
        max_epochs: 7,
        ..Default::default()
    };
    let x0 = DVector::from_vec(vec![-1.2, 1.0]);
    for r in [
        bfgs(&mut rosenbrock, &x0, &options, None).unwrap(),
        lbfgs(&mut rosenbrock, &x0, 5, &options, None).unwrap(),
    ] {
        assert_eq!(r.stop_reason, StopReason::MaxEpochs);
        assert_eq!(r.epochs, 7);
        assert_eq!(r.history.len(), 8);
        // Armijo: every accepted step decreases the cost.
        assert!(r.history.windows(2).all(|w| w[1].cost < w[0].cost));
        assert_eq!(r.cost, r.history[7].cost);
    }
}

#[test]
fn validation_failures_stop_and_return_the_best_validation_iterate() {
    // Training cost ‖x − a‖², "validation" cost ‖x − b‖²: the iterates move
    // from x0 towards a, first approaching b and then leaving it.
    let a = DVector::from_vec(vec![4.0, 0.0]);
    let b = DVector::from_vec(vec![1.0, 0.5]);
    let mut train = |x: &DVector<f64>, g: &mut DVector<f64>| {
        let e = x - &a;
        g.copy_from(&(2.0 * &e));
        e.norm_squared() * (1.0 + 0.1 * x[0].sin().powi(2))
    };
    let mut validation = |x: &DVector<f64>| Ok((x - &b).norm_squared());
    let mut line_search = hand_nn::LineSearchOptions::default();
    line_search.max_step = 0.5;
    let mut options = OptimOptions::default();
    options.stop = StopCriteria {
        max_fail: 2,
        ..Default::default()
    };
    options.line_search = line_search;
    let x0 = DVector::from_vec(vec![-2.0, 0.0]);
    let r = bfgs(&mut train, &x0, &options, Some(&mut validation)).unwrap();
    assert_eq!(r.stop_reason, StopReason::ValidationFailures, "{r:?}");
    let vals: Vec<f64> = r
        .history
        .iter()
        .map(|h| h.validation_cost.unwrap())
        .collect();
    let (best, best_v) = vals
        .iter()
        .enumerate()
        .min_by(|x, y| x.1.total_cmp(y.1))
        .unwrap();
    assert_eq!(r.best_epoch, best);
    assert_eq!(validation(&r.x).unwrap(), *best_v);
    assert_eq!(r.epochs, best + 2);
    assert!(r.epochs < r.history.len());
}
