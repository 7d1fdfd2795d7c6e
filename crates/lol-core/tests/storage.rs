//! The radiation model's storage function `V = xi^T P xi / 2` as the core evaluates it
//! (over the upper triangle of P) against the dense quadratic form formed here.

use lol_core::forces::radiation::StateSpaceRadiation;
use lol_core::forces::ShipForce;
use nalgebra::{Matrix6, Vector3};
use rand::{Rng, SeedableRng};

#[test]
fn stored_energy_is_the_dense_quadratic_form() {
    let mut rng = rand::rngs::StdRng::seed_from_u64(5);
    // 11 complex states over a few elements, so the rows have tails of every length mod 4
    let n = 11;
    let inf: Vec<usize> = (0..n).map(|k| [2, 3, 3, 4, 5][k % 5]).collect();
    let rad: Vec<usize> = (0..n).map(|k| [2, 3, 4, 4, 1][k % 5]).collect();
    let poles: Vec<(f64, f64)> = (0..n).map(|_| (-rng.random_range(0.1..2.0), rng.random_range(0.1..3.0))).collect();
    let res: Vec<(f64, f64)> = (0..n).map(|_| (rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0))).collect();
    let w = vec![2.0; n];
    let model = StateSpaceRadiation::new(&inf, &rad, &poles, &res, &w, Matrix6::identity(), Vector3::zeros()).unwrap();
    // every real coordinate but one (V need not cover all), in a shuffled order
    let mut coords: Vec<usize> = (0..2 * n).filter(|&c| c != 7).collect();
    coords.reverse();
    coords.swap(0, 5);
    let m = coords.len();
    let b: Vec<f64> = (0..m * m).map(|_| rng.random_range(-1.0..1.0)).collect();
    let mut p = vec![0.0; m * m]; // B^T B: symmetric, positive semi-definite
    for i in 0..m {
        for j in 0..m {
            p[i * m + j] = (0..m).map(|k| b[k * m + i] * b[k * m + j]).sum();
        }
    }
    let model = model.with_storage(&coords, &p, [0.0; 6]).unwrap();
    let n_poles = (model.n_states() - 1) / 2;
    let slots = model.model_state_slots().to_vec();
    for _ in 0..20 {
        let states: Vec<f64> = (0..model.n_states()).map(|_| rng.random_range(-3.0..3.0)).collect();
        let xi: Vec<f64> =
            coords.iter().map(|&c| states[if c % 2 == 0 { slots[c / 2] } else { n_poles + slots[c / 2] }]).collect();
        let dense: f64 = 0.5 * (0..m).map(|i| (0..m).map(|j| xi[i] * p[i * m + j] * xi[j]).sum::<f64>()).sum::<f64>();
        let got = model.stored_energy(&states);
        assert!((got - dense).abs() <= 1e-12 * dense.abs().max(1.0), "V = {got}, dense form {dense}");
        assert!(got > 0.0);
    }
}
