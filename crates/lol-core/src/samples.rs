//! One run per sample, each its own, in parallel: sampled lifting configurations
//! (each from its own static start), breaking loads of the remaining rope, and samples
//! with their own extra forces (a Monte Carlo's sea and gusts), first failure and delay.
//! Each sample's outcome equals [`crate::sweep::sweep_delays`] of that sample's system
//! with its one delay, bit for bit, whatever the number of threads.

use crate::early_stop::{certificate_with, Barrier};
use crate::error::{Error, Result};
use crate::model::System;
use crate::state::{initial_extra, Mech, SimState};
use crate::statics::start_mech;
use crate::sweep::{sweep_delays, sweep_delays_with, Outcome, SweepSpec};
use nalgebra::Vector3;
use rayon::prelude::*;

/// One sampled lifting configuration: crane tips in ship axes from the ship COG
/// ([first to fail, remaining]), suspended length, the time of the first failure and
/// the delay of the second after it.
#[derive(Debug, Clone, Copy)]
pub struct Configuration {
    pub crane_tips: [Vector3<f64>; 2],
    pub hook_length: f64,
    /// When the first rope fails [s]: 0 at the start (the start on the remaining rope,
    /// as in every run without a two-rope phase); later, the load rides on both ropes
    /// until then (the two-rope phase, [`crate::tandem`]).
    pub first_failure: f64,
    /// Time from the first failure to the second [s].
    pub delay: f64,
}

/// Outcomes of one run per configuration, each from its own static start (both ropes
/// vertical, ship in equilibrium), in parallel. Each equals [`sweep_delays`] of that
/// configuration's system with its one delay. The force models are shared, not copied.
///
/// `barrier`: the early stop's barrier of `base`'s ship built before, used if it fits
/// `spec` (the same outcomes, bit for bit; else one is built).
pub fn sample_configurations(
    base: &System,
    samples: &[Configuration],
    spec: &SweepSpec,
    barrier: Option<&std::sync::Arc<Barrier>>,
) -> Result<Vec<Outcome>> {
    // the ship alone is the same in every configuration: one certificate
    let cert = certificate_with(base, spec, barrier)?;
    samples
        .par_iter()
        .enumerate()
        .map(|(i, c)| {
            // the error keeps its kind; its text names the sample
            let with_sample = |e: Error| {
                let at = format!("sample {i} (hook_length {} m)", c.hook_length);
                match e {
                    Error::InvalidInput { name, reason } => {
                        Error::InvalidInput { name: format!("{at}: {name}"), reason }
                    }
                    Error::TableRange { time, reason } => Error::TableRange { time, reason: format!("{at}: {reason}") },
                    Error::NotConverged { solve, iterations, detail } => {
                        Error::NotConverged { solve: format!("{at}: {solve}"), iterations, detail }
                    }
                    other => Error::Numerical(format!("{at}: {other}")),
                }
            };
            let sys = base.with_geometry(c.crane_tips, c.hook_length).map_err(with_sample)?;
            let mut mech = start_mech(&sys).map_err(with_sample)?;
            let (mut spec, mut delay) = (*spec, c.delay);
            if c.first_failure != 0.0 {
                mech = Mech::Tandem(crate::tandem::tandem_of(&sys, &mech).map_err(with_sample)?);
                spec.first_failure = Some(c.first_failure);
                delay += c.first_failure;
            }
            let start = SimState { time: 0.0, mech, extra: initial_extra(&sys, 0.0, &mech) };
            let cert = cert.as_ref().map(|c| c.on(&sys));
            let out = sweep_delays_with(&sys, &start, &[delay], &spec, cert.as_ref()).map_err(with_sample)?;
            Ok(out[0])
        })
        .collect::<Vec<Result<Outcome>>>()
        .into_iter()
        .collect() // the first failing sample by index, whatever the threads
}

/// Outcomes of one run per breaking load of the remaining rope (`None`: it never fails
/// by tension), run `i` failing at `delays[i]` if the tension has not broken it before
/// (`None`: no prescribed failure). Each run is its own, in parallel, and equals
/// [`sweep_delays`] of the system with that breaking load and the one delay, bit for
/// bit (a run without a delay: with the delay at the end of the run). The failure time
/// is an outcome (`Outcome::failure_time`). `barrier`: as in [`sample_configurations`].
pub fn sweep_breaking_loads(
    sys: &System,
    start: &SimState,
    breaking_loads: &[Option<f64>],
    delays: &[Option<f64>],
    spec: &SweepSpec,
    barrier: Option<&std::sync::Arc<Barrier>>,
) -> Result<Vec<Outcome>> {
    let cert = certificate_with(sys, spec, barrier)?;
    if delays.len() != breaking_loads.len() {
        return Err(Error::invalid(
            "delays",
            format!("has {} values for {} breaking loads: give one a run", delays.len(), breaking_loads.len()),
        ));
    }
    breaking_loads
        .par_iter()
        .zip(delays.par_iter())
        .enumerate()
        .map(|(i, (&b, &delay))| {
            let mut ropes = *sys.ropes();
            ropes[crate::model::REMAINING_ROPE].breaking_load = b;
            let named = |e: Error| match e {
                Error::InvalidInput { name, reason } if name.contains("breaking_load") => {
                    Error::InvalidInput { name: format!("breaking_loads[{i}]"), reason }
                }
                Error::InvalidInput { name, reason } if name.starts_with("delay") => {
                    Error::InvalidInput { name: format!("delays[{i}]"), reason }
                }
                other => other,
            };
            let s = sys.with_geometry(*sys.crane_tips(), sys.hook_length())?.with_ropes(ropes).map_err(named)?;
            // "no prescribed failure" is a delay at the end of the run (it does not fail within it)
            let d = delay.unwrap_or(start.time + spec.duration);
            let cert = cert.as_ref().map(|c| c.on(&s));
            let mut out = sweep_delays_with(&s, start, &[d], spec, cert.as_ref()).map_err(named)?;
            out.pop().ok_or_else(|| Error::Numerical("internal: no outcome".into()))
        })
        .collect::<Vec<Result<Outcome>>>()
        .into_iter()
        .collect()
}

// ---------------------------------------------------------------- samples, each with forces of its own

/// One sample of [`sample_forces`]: its own forces after the base system's (e.g. its
/// realisation of the sea, a `WaveExcitation`, and of the gusts, a `Wind`), when its
/// first rope fails and the delay of the second after it.
#[derive(Clone)]
pub struct ForcedSample {
    pub forces: Vec<std::sync::Arc<dyn crate::forces::ShipForce>>,
    /// When the first rope fails [s]: 0 at the start (the run starts from `start`, on the
    /// remaining rope); later, from the two-rope start (`tandem_start`), the load riding
    /// on both ropes until then (the two-rope phase, [`crate::tandem`]).
    pub first_failure: f64,
    /// Time from the first failure to the second [s].
    pub delay: f64,
    /// The run's length from the start [s] (`None`: the spec's).
    pub duration: Option<f64>,
}

/// Outcomes of one run per sample, sample `i` on `base` with `samples[i].forces` after
/// its other force models, its first rope failing at `samples[i].first_failure` and
/// the second `samples[i].delay` after it: from `start` when the first failure is at
/// 0, else from `tandem_start` (both states of `base` with the extra forces' states
/// appended), in parallel. Each equals [`sweep_delays`] of `base` with the sample's
/// forces from that start with its one delay (and the first failure of the spec), bit
/// for bit, whatever the threads. The early stop is each run's own certificate (none
/// where a force's energy cannot be bounded).
pub fn sample_forces(
    base: &System,
    samples: &[ForcedSample],
    start: &SimState,
    tandem_start: Option<&SimState>,
    spec: &SweepSpec,
) -> Result<Vec<Outcome>> {
    samples
        .par_iter()
        .enumerate()
        .map(|(i, sample)| {
            let named = |e: Error| match e {
                Error::InvalidInput { name, reason } => {
                    Error::InvalidInput { name: format!("sample {i}: {name}"), reason }
                }
                other => other,
            };
            let mut own: Option<System> = None;
            for force in &sample.forces {
                own = Some(own.as_ref().unwrap_or(base).with_force(force.clone()).map_err(named)?);
            }
            let sys = own.as_ref().unwrap_or(base);
            let (mut spec, mut delay, mut from) = (*spec, sample.delay, start);
            spec.duration = sample.duration.unwrap_or(spec.duration);
            if sample.first_failure != 0.0 {
                from = tandem_start.ok_or_else(|| {
                    named(Error::invalid(
                        "first_failure",
                        "is after the start but no two-rope start was given: give tandem_start",
                    ))
                })?;
                spec.first_failure = Some(sample.first_failure);
                delay += sample.first_failure;
            }
            let mut out = sweep_delays(sys, from, &[delay], &spec).map_err(named)?;
            out.pop().ok_or_else(|| Error::Numerical("internal: no outcome".into()))
        })
        .collect::<Vec<Result<Outcome>>>()
        .into_iter()
        .collect() // the first failing sample by index, whatever the threads
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::forces::{RollDamping, ShipForce};
    use crate::sweep::tests::{damped, start};
    use std::sync::Arc;
    /// Each sample with its own forces is the sweep of the lift with those forces, bit for
    /// bit; a sample whose first rope fails later runs from the two-rope start with that
    /// first failure, as the sweep of its system does.
    #[test]
    fn samples_with_their_own_forces_are_the_sweeps_of_their_systems() {
        let sys = damped();
        let forces: Vec<Arc<dyn ShipForce>> =
            [1e8, 4e8].iter().map(|&d| Arc::new(RollDamping::new(d, 0.0).unwrap()) as Arc<dyn ShipForce>).collect();
        // the starts hold the extra force's states too (the same for both dampings)
        let with = sys.with_force(forces[0].clone()).unwrap();
        let s = start(&with);
        let tandem = crate::tandem::tandem_of(&with, &s.mech).unwrap();
        let ts =
            SimState { time: 0.0, mech: Mech::Tandem(tandem), extra: initial_extra(&with, 0.0, &Mech::Tandem(tandem)) };
        let spec = SweepSpec {
            first_failure: None,
            duration: 4.0,
            dt: 0.02,
            side: -1.0,
            capsize_angle: 1.5,
            early_stop: false,
        };
        let samples: Vec<ForcedSample> = [(0, 0.0), (1, 0.0), (0, 0.8), (1, 0.5)]
            .iter()
            .map(|&(k, t1)| ForcedSample {
                forces: vec![forces[k].clone()],
                first_failure: t1,
                delay: 1.5,
                duration: None,
            })
            .collect();
        let out = sample_forces(&sys, &samples, &s, Some(&ts), &spec).unwrap();
        for (i, sample) in samples.iter().enumerate() {
            let own = sys.with_force(sample.forces[0].clone()).unwrap();
            let expected = if sample.first_failure == 0.0 {
                sweep_delays(&own, &s, &[sample.delay], &spec).unwrap()[0]
            } else {
                let spec = SweepSpec { first_failure: Some(sample.first_failure), ..spec };
                sweep_delays(&own, &ts, &[sample.first_failure + sample.delay], &spec).unwrap()[0]
            };
            assert_eq!(out[i], expected);
        }
        assert_ne!(out[0], out[1], "the two dampings give two outcomes");
        assert_ne!(out[0], out[2], "the first failure moves the outcome");
        assert_eq!(out[2].delay, 0.8 + 1.5, "the second failure is at the first plus the delay");
        assert!(
            sample_forces(&sys, &samples, &s, None, &spec).is_err(),
            "a later first failure needs the two-rope start"
        );
    }
}
