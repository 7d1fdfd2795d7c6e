//! Applied forces on the ship: the one interface through which hydrostatics,
//! radiation, viscous damping and wave excitation enter the equations of motion (eq. 2.70).
//!
//! Gravity on ship and load is built into the dynamics; everything else acting on the
//! ship is a [`ShipForce`]. A force may carry internal states (radiation state-space):
//! they are integrated on the same RK4 stages as the bodies (the radiation's own
//! states by its closed form, [`ShipForce::n_own_states`]) and survive the second
//! failure. Frames: force in E, moment in ship axes S about the ship COG
//! (`docs/conventions.md`).

use crate::error::Result;
use nalgebra::{Matrix3, Matrix6, Vector3, Vector6};

/// Pose and velocity of the ship handed to force models.
#[derive(Debug, Clone, Copy)]
pub struct ShipKinematics {
    pub time: f64,
    /// Ship COG in E.
    pub position: Vector3<f64>,
    /// `R_ES`.
    pub rotation: Matrix3<f64>,
    /// Velocity of the ship COG, E coordinates.
    pub velocity: Vector3<f64>,
    /// `S_omega_ES`, ship axes.
    pub angular_velocity: Vector3<f64>,
}

/// One stage of an RK4 step, as a force model with states of its own sees it.
pub struct Stage<'a> {
    /// 0..4: the stages at t, t + h/2, t + h/2, t + h.
    pub index: usize,
    /// The step size.
    pub h: f64,
    /// The force's states at the start of the step (its own states keep these values
    /// through the stages; see [`ShipForce::n_own_states`]).
    pub start: &'a [f64],
    /// The force's per-step workspace ([`ShipForce::scratch_len`]): what it keeps from
    /// one stage to the next and to [`ShipForce::finish_step`].
    pub scratch: &'a mut [f64],
    /// Whether this step continues the last one taken on this scratch: the force's
    /// states at `start` are the very values its [`ShipForce::finish_step`] left there,
    /// with this scratch as it left it (the stepper knows: [`crate::integrator::ForceStates`]).
    /// Then what `finish_step` computed for the next step may be used; never true for a
    /// force with [`ShipForce::after_step`], which changes its states after it.
    pub continued: bool,
}

/// Force (E coordinates) and moment about the ship COG (S coordinates).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Wrench {
    pub force: Vector3<f64>,
    pub moment: Vector3<f64>,
}

impl Wrench {
    pub fn zero() -> Self {
        Wrench { force: Vector3::zeros(), moment: Vector3::zeros() }
    }
}

impl std::ops::AddAssign for Wrench {
    fn add_assign(&mut self, o: Wrench) {
        self.force += o.force;
        self.moment += o.moment;
    }
}

/// How a force model enters the energy bound of a sweep's early stop (`sweep.rs`).
#[derive(Debug, Clone, PartialEq)]
pub enum EnergyRole {
    /// Conservative: its potential is [`ShipForce::potential_energy`].
    Potential,
    /// Never does positive work on the ship.
    Dissipative,
    /// Passive, with the energy [`ShipForce::stored_energy`] `>= 0` in its states and
    /// `d(stored)/dt <= -(its power on the ship) + sum_i epsilon_i v_i^2`, where `v` is the
    /// velocity `[v, omega]` (ship axes) of the point `cog_to_reference` from the ship COG.
    Storage { epsilon: Vector6<f64>, cog_to_reference: Vector3<f64> },
    /// No bound known: why.
    Unknown(String),
}

pub trait ShipForce: Send + Sync {
    /// Name used in error messages.
    fn name(&self) -> &str;
    /// Number of internal states (0 for memoryless forces).
    fn n_states(&self) -> usize {
        0
    }
    /// The wrench at this instant; writes the rates of the internal states.
    fn wrench(&self, kin: &ShipKinematics, states: &[f64], state_rates: &mut [f64]) -> Result<Wrench>;
    /// The largest rate |lambda| [1/s] of the force's own internal dynamics (e.g. the
    /// fastest radiation pole), for the time-step check. 0 for memoryless forces.
    fn fastest_rate(&self) -> f64 {
        0.0
    }
    /// Refuses a simulation time step the model cannot work with (e.g. a convolution
    /// kernel sampled at another step).
    fn check_time_step(&self, _dt: f64) -> Result<()> {
        Ok(())
    }
    /// Initial internal states for a run that starts with the ship in `kin` (zeros by
    /// default: no memory of motion before the start).
    fn init_states(&self, _kin: &ShipKinematics, states: &mut [f64]) {
        states.fill(0.0);
    }
    /// Called after each completed RK4 step with the new ship kinematics, for states
    /// that are not integrated (a convolution's velocity history); only for the forces
    /// whose [`ShipForce::has_after_step`] says so.
    fn after_step(&self, _kin: &ShipKinematics, _states: &mut [f64]) {}
    /// Whether [`ShipForce::after_step`] does anything (the stepper forms the ship's
    /// kinematics after a step only if some force needs them).
    fn has_after_step(&self) -> bool {
        false
    }
    /// Index (within this force's states) of a state that accumulates the work the
    /// force does on the ship, if it has one: written to every output record.
    fn work_state(&self) -> Option<usize> {
        None
    }
    /// Added mass (infinite-frequency) in ship axes about the ship COG, 6x6 in the DOF
    /// order `[surge, sway, heave, roll, pitch, yaw]`; it joins the ship's inertia.
    fn added_mass(&self) -> Option<Matrix6<f64>> {
        None
    }
    /// Number of leading states `[0, n)` that the force advances itself over an RK4
    /// step, because it knows a step of them in closed form (linear states driven by
    /// the ship's velocity: the radiation state-space, by the integrating-factor RK4 on
    /// the body's stages). RK4 neither forms stage values nor combines rates for them;
    /// [`ShipForce::stage_wrench`] reads them from `Stage::start` and
    /// [`ShipForce::finish_step`] advances them. The result must be a step of at least
    /// fourth order of the same equations, on the body's four stages.
    fn n_own_states(&self) -> usize {
        0
    }
    /// Whether the own states after [`ShipForce::finish_step`] are finite whenever the
    /// step's start states and stage inputs are (a linear update, short of overflow
    /// past 1e308). Then the stepper does not scan them for non-finite values each step:
    /// the stage inputs are finite when the new body state is (each stage's state is the
    /// start plus a multiple of a rate that enters the body state's combination), and an
    /// overflow makes the force's output non-finite at the next stage, so that the body
    /// state is caught one step later.
    fn own_states_stay_finite(&self) -> bool {
        false
    }
    /// Length of the per-step workspace handed to the stage calls.
    fn scratch_len(&self) -> usize {
        0
    }
    /// The wrench at one stage of an RK4 step; writes the rates of the RK4-integrated
    /// states (the own states' entries of `states` are stale and must not be read).
    /// By default the instantaneous [`ShipForce::wrench`].
    fn stage_wrench(
        &self,
        kin: &ShipKinematics,
        states: &[f64],
        state_rates: &mut [f64],
        _stage: Stage,
    ) -> Result<Wrench> {
        self.wrench(kin, states, state_rates)
    }
    /// Advances the own states over the step whose four stages were just evaluated.
    fn finish_step(&self, _h: f64, _states: &mut [f64], _scratch: &mut [f64]) {}
    /// Checks this model's part of a start state (`states`, [`ShipForce::n_states`] long)
    /// beyond finiteness; `Err(reason)` names what is wrong.
    fn check_states(&self, _states: &[f64]) -> std::result::Result<(), String> {
        Ok(())
    }

    /// For a model valid over a range of heave only (a table): the heights of the ship
    /// COG [m] it covers with the ship level, which bracket the static start's search.
    fn level_heave_range(&self) -> Option<(f64, f64)> {
        None
    }

    /// Potential energy for conservative forces (None if the force has none).
    fn potential_energy(&self, _kin: &ShipKinematics) -> Option<f64> {
        None
    }

    /// How the force enters the energy bound of the early stop.
    fn energy_role(&self) -> EnergyRole {
        EnergyRole::Unknown(format!("{} has no energy bound", self.name()))
    }

    /// The energy held in the force's states (`EnergyRole::Storage`), 0 otherwise.
    fn stored_energy(&self, _states: &[f64]) -> f64 {
        0.0
    }
}

pub mod convolution;
pub mod damping;
pub mod drag;
pub mod linear;
pub mod radiation;
pub mod table;
pub mod waves;
pub mod wind;

pub use convolution::ConvolutionRadiation;
pub use damping::RollDamping;
pub use drag::CrossFlowDrag;
pub use linear::LinearHydrostatics;
pub use radiation::StateSpaceRadiation;
pub use table::HydrostaticTable;
pub use waves::WaveExcitation;
pub use wind::Wind;
