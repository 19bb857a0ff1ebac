//! Our BFGS against argmin's BFGS (Vec<f64> parameters, `vec` backend,
//! More–Thuente line search) from the same starting point on the same
//! objectives: Rosenbrock and the MSE of a small seeded MLP problem.

use std::cell::RefCell;

use argmin::core::{CostFunction, Error, Executor, Gradient, State};
use argmin::solver::linesearch::MoreThuenteLineSearch;
use argmin::solver::quasinewton::BFGS;
use hand_nn::{
    bfgs, lbfgs, nguyen_widrow, Activation, Architecture, LayerSpec, MseObjective, Objective,
    OptimOptions, StopCriteria, StopReason,
};
use nalgebra::{DMatrix, DVector};

/// Any of our objectives seen through argmin's traits.
struct Problem<O>(RefCell<O>);

impl<O: Objective> CostFunction for Problem<O> {
    type Param = Vec<f64>;
    type Output = f64;
    fn cost(&self, p: &Vec<f64>) -> Result<f64, Error> {
        let mut g = DVector::zeros(p.len());
        Ok(self
            .0
            .borrow_mut()
            .evaluate(&DVector::from_column_slice(p), &mut g)?)
    }
}

impl<O: Objective> Gradient for Problem<O> {
    type Param = Vec<f64>;
    type Gradient = Vec<f64>;
    fn gradient(&self, p: &Vec<f64>) -> Result<Vec<f64>, Error> {
        let mut g = DVector::zeros(p.len());
        self.0
            .borrow_mut()
            .evaluate(&DVector::from_column_slice(p), &mut g)?;
        Ok(g.as_slice().to_vec())
    }
}

/// argmin BFGS from x0 with H₀ = I; returns (best cost, best x, iterations).
fn argmin_bfgs<O: Objective>(objective: O, x0: &DVector<f64>) -> (f64, DVector<f64>, u64) {
    let n = x0.len();
    let identity: Vec<Vec<f64>> = (0..n)
        .map(|i| (0..n).map(|j| if i == j { 1.0 } else { 0.0 }).collect())
        .collect();
    let solver = BFGS::new(MoreThuenteLineSearch::new())
        .with_tolerance_grad(1e-10)
        .unwrap()
        .with_tolerance_cost(0.0)
        .unwrap();
    let res = Executor::new(Problem(RefCell::new(objective)), solver)
        .configure(|s| {
            s.param(x0.as_slice().to_vec())
                .inv_hessian(identity)
                .max_iters(5000)
        })
        .run()
        .unwrap();
    let state = res.state();
    (
        state.get_best_cost(),
        DVector::from_vec(state.get_best_param().unwrap().clone()),
        state.get_iter(),
    )
}

fn tight(max_epochs: usize) -> OptimOptions {
    {
        let mut options = OptimOptions::default();
        options.stop = StopCriteria {
            max_epochs,
            min_grad: 1e-10,
            ..Default::default()
        };
        options
    }
}

fn rosenbrock(x: &DVector<f64>, g: &mut DVector<f64>) -> f64 {
    let (a, b) = (x[1] - x[0] * x[0], 1.0 - x[0]);
    g[0] = -400.0 * a * x[0] - 2.0 * b;
    g[1] = 200.0 * a;
    100.0 * a * a + b * b
}

#[test]
fn rosenbrock_same_minimum_as_argmin() {
    let x0 = DVector::from_vec(vec![-1.2, 1.0]);
    let ours = bfgs(&mut rosenbrock, &x0, &tight(1000), None).unwrap();
    let (cost, x, iters) = argmin_bfgs(rosenbrock, &x0);
    println!(
        "Rosenbrock: ours C = {:e} in {} epochs; argmin C = {cost:e} in {iters} iterations; ‖Δx‖ = {:e}",
        ours.cost,
        ours.epochs,
        (&ours.x - &x).norm()
    );
    assert!(ours.cost < 1e-16 && cost < 1e-16);
    assert!((ours.cost - cost).abs() < 1e-16);
    assert!((&ours.x - &x).norm() < 1e-8);
}

#[test]
fn mlp_cost_same_minimum_as_argmin() {
    // 2 inputs, 2 sigmoid hidden neurons, 1 linear output; 100 samples of a
    // smooth target on [0, 1]² that 2 neurons cannot represent exactly (so
    // the minimum is an isolated non-zero one); Nguyen–Widrow start with seed 5.
    let arch = Architecture::new(
        2,
        &[LayerSpec::new(2, Activation::Sigmoid)],
        LayerSpec::new(1, Activation::Linear),
    )
    .unwrap();
    let x = DMatrix::from_fn(100, 2, |i, k| {
        let u = (i as f64 * 0.618_033_988_75 + k as f64 * 0.5).fract();
        if k == 0 {
            i as f64 / 99.0
        } else {
            u
        }
    });
    let t = DMatrix::from_fn(100, 1, |i, _| {
        (3.0 * x[(i, 0)]).sin() * (1.0 - x[(i, 1)]) + x[(i, 1)] * x[(i, 1)]
    });
    let w0 = nguyen_widrow(&arch, (0.0, 1.0), 5).unwrap();
    let mut obj = MseObjective::new(arch.clone(), &x, &t).unwrap();
    let ours = bfgs(&mut obj, &w0, &tight(5000), None).unwrap();
    let (cost, w, iters) = argmin_bfgs(MseObjective::new(arch, &x, &t).unwrap(), &w0);
    let rel = (ours.cost - cost).abs() / cost.max(1e-300);
    println!(
        "MLP 2-2-1: ours C = {:e}, ‖g‖ = {:e} in {} epochs ({:?}); argmin C = {cost:e} in {iters} iterations; relative difference {rel:e}; ‖Δw‖ = {:e}",
        ours.cost,
        ours.grad_norm,
        ours.epochs,
        ours.stop_reason,
        (&ours.x - &w).norm()
    );
    assert_eq!(ours.stop_reason, StopReason::MinGradient);
    assert!(rel < 1e-10, "relative cost difference {rel:e}");
    assert!((&ours.x - &w).norm() < 1e-6);

    // Our L-BFGS reaches the same minimum.
    let limited = lbfgs(&mut obj, &w0, 10, &tight(20_000), None).unwrap();
    let rel_l = (limited.cost - cost).abs() / cost;
    println!(
        "MLP 2-2-1: our L-BFGS C = {:e} in {} epochs ({:?}); relative difference to argmin {rel_l:e}; ‖Δw‖ = {:e}",
        limited.cost,
        limited.epochs,
        limited.stop_reason,
        (&limited.x - &w).norm()
    );
    assert!(rel_l < 1e-10, "L-BFGS relative cost difference {rel_l:e}");
}
