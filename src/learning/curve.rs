//! Learning curves: what a run's greedy policies earn on its training tasks as its practical
//! experiences accumulate, the first plot anyone asks of a learner.
//!
//! A [`CurveProbe`] holds a run's two sets of training tasks (the simple instances of the
//! first phase, the complex families' scenarios of the second) with their best rewards,
//! searched once. It is measured whenever the network changes (the greedy policies cannot
//! change otherwise) and at the phase boundary; measuring plans and executes each task on
//! the simulator without counting a practical experience, as the evaluation does; a
//! [`CurveRecorder`] decides when, as a run learns.
//! [`mean_curve`] puts a case's runs on one axis of experiences (a run holds its last value
//! after it ended) and gives the mean and standard deviation over runs at each point.

use serde::Serialize;

use super::learner::Learner;
use crate::distance::DistanceFunction;
use crate::evaluate::{mean_std, normalize};
use crate::planner::{Imitation, ImitationError, PlannerConfig};
use crate::task::{ExecuteError, Task};
use crate::world::AgentSpec;

/// One measurement of a run.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CurvePoint {
    /// Practical experiences so far.
    pub experiences: u64,
    /// The phase the run was in (1 or 2); the boundary is measured in both.
    pub phase: u8,
    /// Mean reward/best of the greedy policies on the simple instances (phase 1's tasks).
    pub simple: f64,
    /// Mean reward/best of the greedy policies on the complex training scenarios (phase 2's).
    pub complex: f64,
}

/// A run's learning curve.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LearningCurve {
    /// Practical experiences when the second phase began.
    pub phase2_from: u64,
    /// The measurements, in order.
    pub points: Vec<CurvePoint>,
}

/// Why a task could not be measured.
#[derive(Debug, thiserror::Error)]
pub enum CurveError {
    /// Planning failed.
    #[error("learning curve, task {task}: {source}")]
    Plan {
        /// The task id.
        task: String,
        /// Why.
        source: ImitationError,
    },
    /// The simulator refused the plan.
    #[error("learning curve, task {task}: {source}")]
    Execute {
        /// The task id.
        task: String,
        /// Why.
        source: ExecuteError,
    },
}

/// A run's training tasks, ready to be measured.
pub struct CurveProbe<'a> {
    agent: &'a AgentSpec,
    planner: PlannerConfig,
    /// (task, best reward) of phase 1 and of phase 2; tasks whose best is unknown are left out.
    sets: [Vec<(&'a Task, f64)>; 2],
}

impl<'a> CurveProbe<'a> {
    /// Searches each task's best reward once.
    pub fn new(
        simple: &'a [Vec<Task>],
        complex: &'a [Vec<Task>],
        agent: &'a AgentSpec,
        planner: PlannerConfig,
    ) -> Result<Self, CurveError> {
        let set = |families: &'a [Vec<Task>]| -> Result<Vec<(&'a Task, f64)>, CurveError> {
            let mut out = Vec::new();
            for task in families.iter().flatten() {
                let imitation =
                    Imitation::new(task, agent).map_err(|source| CurveError::Plan { task: task.id.clone(), source })?;
                if let Some(best) = imitation.best_reward() {
                    out.push((task, best));
                }
            }
            Ok(out)
        };
        Ok(Self { agent, planner, sets: [set(simple)?, set(complex)?] })
    }

    /// Mean reward/best of the greedy policies under `distance`, per set.
    pub fn measure(&self, distance: &dyn DistanceFunction) -> Result<(f64, f64), CurveError> {
        let mean = |set: &[(&Task, f64)]| -> Result<f64, CurveError> {
            let mut scores = Vec::with_capacity(set.len());
            for &(task, best) in set {
                let plan = Imitation::checked(task, self.agent, Some(best))
                    .plan(distance, &self.planner)
                    .map_err(|source| CurveError::Plan { task: task.id.clone(), source })?;
                let execution = task
                    .execute(self.agent, &plan.actions)
                    .map_err(|source| CurveError::Execute { task: task.id.clone(), source })?;
                scores.push(normalize(execution.score.reward, best));
            }
            Ok(mean_std(&scores).0)
        };
        Ok((mean(&self.sets[0])?, mean(&self.sets[1])?))
    }
}

/// What a run records of its curve while it learns: a measurement whenever the network
/// changed since the last one, at the phase boundary and at the end. Without a probe (no
/// curve asked for) it records nothing and measures nothing.
pub struct CurveRecorder<'a> {
    probe: Option<CurveProbe<'a>>,
    curve: LearningCurve,
    /// The network version last measured.
    measured: Option<u64>,
    /// The first measurement that failed; the run fails with it at the end.
    error: Option<CurveError>,
}

impl<'a> CurveRecorder<'a> {
    /// A recorder measuring with `probe`, or none.
    pub fn new(probe: Option<CurveProbe<'a>>) -> Self {
        Self { probe, curve: LearningCurve { phase2_from: 0, points: Vec::new() }, measured: None, error: None }
    }

    /// Measures if the learner's network changed since the last measurement (the greedy
    /// policies change only with it), or if there was none yet.
    pub fn observe(&mut self, learner: &Learner, phase: u8) {
        if self.measured != Some(learner.version()) {
            self.measure(learner, phase);
        }
    }

    /// The second phase begins at the learner's experiences so far; measured there.
    pub fn begin_phase2(&mut self, learner: &Learner) {
        self.curve.phase2_from = learner.counters().practical_experiences;
        self.measure(learner, 2);
    }

    /// The curve, measured once more at the run's last experience if it does not reach it,
    /// or the first measurement's error; `None` without a probe.
    pub fn finish(mut self, learner: &Learner) -> Result<Option<LearningCurve>, CurveError> {
        if self.probe.is_none() {
            return Ok(None);
        }
        let end = learner.counters().practical_experiences;
        if self.curve.points.last().is_none_or(|p| p.experiences < end) {
            self.measure(learner, 2);
        }
        match self.error {
            Some(error) => Err(error),
            None => Ok(Some(self.curve)),
        }
    }

    fn measure(&mut self, learner: &Learner, phase: u8) {
        let Some(probe) = &self.probe else { return };
        self.measured = Some(learner.version());
        match probe.measure(learner.network()) {
            Ok((simple, complex)) => {
                let experiences = learner.counters().practical_experiences;
                self.curve.points.push(CurvePoint { experiences, phase, simple, complex });
            }
            Err(error) => {
                self.error.get_or_insert(error);
            }
        }
    }
}

/// One point of a case's mean curve.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct MeanPoint {
    /// Practical experiences.
    pub experiences: u64,
    /// Simple instances: mean and standard deviation over runs.
    pub simple: (f64, f64),
    /// Complex training scenarios: mean and standard deviation over runs.
    pub complex: (f64, f64),
    /// How many runs practised beyond this point (the others hold their last value; at the
    /// last point, none).
    pub running: usize,
}

/// A case's curve over runs.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MeanCurve {
    /// How many runs.
    pub runs: usize,
    /// Mean practical experiences at which the second phase began.
    pub phase2_from: f64,
    /// The points, on an even axis of experiences.
    pub points: Vec<MeanPoint>,
}

/// The value of a run's curve at `x` experiences: its last measurement at or before `x`.
fn at(curve: &LearningCurve, x: u64) -> Option<&CurvePoint> {
    curve.points.iter().take_while(|p| p.experiences <= x).last()
}

/// Mean and spread of `curves` at `steps + 1` evenly spaced counts of experiences, from 0 to
/// the most any run made.
pub fn mean_curve(curves: &[&LearningCurve], steps: u64) -> MeanCurve {
    let last = curves.iter().filter_map(|c| c.points.last()).map(|p| p.experiences).max().unwrap_or(0);
    let steps = steps.max(1);
    let points = (0..=steps)
        .map(|i| {
            let x = last * i / steps;
            let values: Vec<&CurvePoint> = curves.iter().filter_map(|c| at(c, x)).collect();
            let simple: Vec<f64> = values.iter().map(|p| p.simple).collect();
            let complex: Vec<f64> = values.iter().map(|p| p.complex).collect();
            let running =
                curves.iter().filter(|c| c.points.last().is_some_and(|p| p.experiences > x) || x == 0).count();
            MeanPoint { experiences: x, simple: mean_std(&simple), complex: mean_std(&complex), running }
        })
        .collect();
    let boundaries: Vec<f64> = curves.iter().map(|c| c.phase2_from as f64).collect();
    MeanCurve { runs: curves.len(), phase2_from: mean_std(&boundaries).0, points }
}

#[cfg(test)]
#[expect(clippy::float_cmp, reason = "the values compared are means of a few halves, exact in f64")]
mod tests {
    use super::*;

    fn curve(phase2_from: u64, points: &[(u64, f64, f64)]) -> LearningCurve {
        LearningCurve {
            phase2_from,
            points: points
                .iter()
                .map(|&(experiences, simple, complex)| CurvePoint {
                    experiences,
                    phase: if experiences < phase2_from { 1 } else { 2 },
                    simple,
                    complex,
                })
                .collect(),
        }
    }

    #[test]
    fn runs_hold_their_last_value_and_are_averaged_on_one_axis() {
        let a = curve(10, &[(0, 0.0, 0.0), (10, 1.0, 0.0), (20, 1.0, 1.0)]);
        let b = curve(30, &[(0, 0.0, 0.0), (30, 0.5, 0.5), (40, 0.5, 1.0)]);
        let mean = mean_curve(&[&a, &b], 4);
        let xs: Vec<u64> = mean.points.iter().map(|p| p.experiences).collect();
        assert_eq!(xs, [0, 10, 20, 30, 40]);
        // At 20, a has learned both sets and b nothing yet; at 40, a holds its last value.
        assert_eq!(mean.points[2].simple, (0.5, 0.5));
        assert_eq!(mean.points[4].simple, (0.75, 0.25));
        assert_eq!(mean.points[4].complex, (1.0, 0.0));
        assert_eq!(mean.points[2].running, 1, "a ended at 20");
        assert_eq!(mean.phase2_from, 20.0);
    }
}
