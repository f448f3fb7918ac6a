//! Moving without inverse kinematics (the seed note's resolved-rate motion): each frame the
//! joints move by `q̇ = J⁺ ξ` (or damped least squares) for a desired tool twist `ξ`, either set
//! with sliders or, in target mode, `v = k (p_target − p_tool)` towards a ball the user drags
//! (linear rows only, so any arm can follow it; speed capped at [`MAX_TARGET_SPEED`]).
//! A plot of `|q̇|` shows the joint rates blowing up near a singularity.

use std::collections::VecDeque;

use eframe::egui;
use nalgebra::{DVector, Point3};

use super::JaclabApp;
use crate::kinematics::resolved_rate::{RateSolver, resolved_rate_step};
use crate::kinematics::{DEFAULT_RANK_TOLERANCE, KinematicsError, RowSet};

/// Resolved-rate motion: the tool follows a desired twist by `q̇ = J⁺ ξ` or damped least squares.
#[derive(Debug, Clone, PartialEq)]
pub struct RateControl {
    /// Integrating the slider twist (the app repaints continuously only while this is on).
    pub running: bool,
    /// Desired tool twist `[v; ω]` (geometric: base axes, tool origin), m/s and rad/s.
    pub twist: [f64; 6],
    /// Damped least squares instead of the pseudo-inverse.
    pub damped: bool,
    /// The damping `λ`.
    pub damping: f64,
    /// Recent `|q̇|`, oldest first.
    pub history: VecDeque<f64>,
    /// Set when a joint limit stopped a joint.
    pub limited: bool,
    /// Target mode: the point (base frame) the tool origin is steered to.
    pub target: Option<Point3<f64>>,
    /// Target mode: the gain `k` (1/s).
    pub gain: f64,
    /// Target mode: the target where the tool stopped getting closer (out of reach, or at a
    /// singularity); motion (and repainting) waits until the target moves.
    pub stalled_at: Option<Point3<f64>>,
}

impl Default for RateControl {
    fn default() -> Self {
        Self {
            running: false,
            twist: [0.0; 6],
            damped: false,
            damping: 0.05,
            history: VecDeque::new(),
            limited: false,
            target: None,
            gain: 2.0,
            stalled_at: None,
        }
    }
}

/// How many `|q̇|` samples the plot keeps.
const HISTORY: usize = 400;
/// The longest time step integrated in one frame (s); slower frames slow the motion down.
pub(super) const MAX_STEP: f64 = 0.05;
/// The most any joint moves in one step (rad or m). Near a singularity the pseudo-inverse asks
/// for rates that grow as `1/σ` (up to `1/tolerance`); the step is then shortened as a whole
/// (the direction of `q̇` kept, `|q̇|` still plotted as computed), so the arm does not jump.
pub const MAX_JOINT_STEP: f64 = 0.2;
/// Target mode: the fastest the tool is asked to move (m/s).
pub const MAX_TARGET_SPEED: f64 = 0.25;
/// Target mode: closer than this (m) the target counts as reached and motion stops.
pub const TARGET_REACHED: f64 = 1e-4;
/// Target mode: a step that brings the tool less than this much closer (m) counts as stalled.
pub const TARGET_STALLED: f64 = 1e-7;

/// Slider labels of the desired twist.
const TWIST_LABELS: [&str; 6] = ["vx (m/s)", "vy (m/s)", "vz (m/s)", "wx (rad/s)", "wy (rad/s)", "wz (rad/s)"];

impl JaclabApp {
    /// The resolved-rate controls.
    pub fn rate(&self) -> &RateControl {
        &self.rate
    }

    /// Target mode on, steering the tool origin to `target` (base frame), or off (`None`).
    pub fn set_rate_target(&mut self, target: Option<Point3<f64>>) {
        self.rate.target = target;
    }

    /// Whether resolved-rate motion should advance this frame.
    pub fn rate_active(&self) -> bool {
        match self.rate.target {
            Some(target) => {
                self.rate.stalled_at != Some(target)
                    && self.target_error(&target).is_some_and(|e| e.norm() > TARGET_REACHED)
            }
            None => self.rate.running,
        }
    }

    fn target_error(&self, target: &Point3<f64>) -> Option<nalgebra::Vector3<f64>> {
        let tool = self.robot.chain.base_from_tool(&self.state.q).ok()?;
        Some(target.coords - tool.translation.vector)
    }

    /// One resolved-rate step of `dt` seconds: integrates `q̇` (clamped to joint limits) and
    /// records `|q̇|`.
    pub fn rate_step(&mut self, dt: f64) -> Result<(), KinematicsError> {
        let solver = if self.rate.damped {
            RateSolver::DampedLeastSquares { damping: self.rate.damping }
        } else {
            RateSolver::PseudoInverse { tolerance: DEFAULT_RANK_TOLERANCE }
        };
        let (desired, rows) = match self.rate.target.and_then(|t| self.target_error(&t)) {
            Some(error) => {
                let mut v = error * self.rate.gain;
                if v.norm() > MAX_TARGET_SPEED {
                    v *= MAX_TARGET_SPEED / v.norm();
                }
                // Never overshoot within one step.
                if v.norm() * dt > error.norm() {
                    v = error / dt;
                }
                (DVector::from_column_slice(v.as_slice()), RowSet::Linear)
            }
            None => (DVector::from_column_slice(&self.rate.twist), RowSet::All),
        };
        let (_, qd) = resolved_rate_step(&self.robot.chain, &self.state.q, &desired, rows, dt, solver)?;
        let largest = qd.amax() * dt;
        let shorten = if !largest.is_finite() {
            0.0
        } else if largest > MAX_JOINT_STEP {
            MAX_JOINT_STEP / largest
        } else {
            1.0
        };
        let mut next: Vec<f64> = self.state.q.iter().zip(qd.iter()).map(|(q, qd)| q + qd * dt * shorten).collect();
        self.rate.limited = false;
        for (value, dof) in next.iter_mut().zip(self.robot.chain.dofs()) {
            if let Some(l) = dof.limits {
                let clamped = value.max(l.lower).min(l.upper);
                self.rate.limited |= clamped != *value;
                *value = clamped;
            }
        }
        let before = self.rate.target.and_then(|t| self.target_error(&t)).map(|e| e.norm());
        self.state.q = next;
        let after = self.rate.target.and_then(|t| self.target_error(&t)).map(|e| e.norm());
        // Stalled: the step closed less than a tenth of what the asked-for speed would (never
        // less than TARGET_STALLED, so rounding cannot keep it running).
        if let (Some(before), Some(after)) = (before, after) {
            let asked = (self.rate.gain * before).min(MAX_TARGET_SPEED) * dt;
            if before - after < (0.1 * asked).max(TARGET_STALLED) {
                self.rate.stalled_at = self.rate.target;
            }
        }
        self.rate.history.push_back(qd.norm());
        while self.rate.history.len() > HISTORY {
            self.rate.history.pop_front();
        }
        Ok(())
    }

    pub(super) fn rate_panel(&mut self, ui: &mut egui::Ui) {
        super::access::heading(ui, "Move without inverse kinematics", 2);
        let mut target_mode = self.rate.target.is_some();
        if ui
            .checkbox(&mut target_mode, "follow a target (drag the orange ball in the view)")
            .on_hover_text("v = k (target − tool), linear rows; the orientation is left free")
            .changed()
        {
            self.rate.target = if target_mode {
                self.robot.chain.base_from_tool(&self.state.q).ok().map(|t| Point3::from(t.translation.vector))
            } else {
                None
            };
            self.rate.running = false;
        }
        self.fit_sliders(ui, TWIST_LABELS.iter().copied().chain(["gain k (1/s)", "damping λ"]));
        if self.rate.target.is_some() {
            ui.add(egui::Slider::new(&mut self.rate.gain, 0.2..=10.0).logarithmic(true).text("gain k (1/s)"));
            if let Some(error) = self.rate.target.and_then(|t| self.target_error(&t)) {
                ui.label(format!("distance to target {:.4} m", error.norm()));
            }
            if self.rate.stalled_at.is_some() && self.rate.stalled_at == self.rate.target {
                ui.colored_label(
                    ui.visuals().warn_fg_color,
                    "the tool stopped getting closer: out of reach or at a singularity",
                );
            }
        } else {
            ui.label("joint rates from a desired tool twist [v; ω] (base axes, tool origin)");
            ui.checkbox(&mut self.rate.running, "run");
            for (i, label) in TWIST_LABELS.iter().enumerate() {
                let range = if i < 3 { -0.2..=0.2 } else { -0.5..=0.5 };
                ui.add(egui::Slider::new(&mut self.rate.twist[i], range).text(*label));
            }
        }
        ui.horizontal_wrapped(|ui| {
            ui.radio_value(&mut self.rate.damped, false, "pseudo-inverse");
            ui.radio_value(&mut self.rate.damped, true, "damped least squares");
        });
        if self.rate.damped {
            ui.add(egui::Slider::new(&mut self.rate.damping, 0.001..=0.5).logarithmic(true).text("damping λ"));
        }
        ui.horizontal(|ui| {
            if ui.button("stop").clicked() {
                self.rate.running = false;
                self.rate.twist = [0.0; 6];
                self.rate.target = None;
            }
            if ui.button("clear plot").clicked() {
                self.rate.history.clear();
            }
        });
        if self.rate.limited {
            ui.colored_label(ui.visuals().warn_fg_color, "a joint limit stopped a joint");
        }
        rate_plot(ui, &self.rate.history);
    }
}

/// A line plot of `|q̇|` over the last samples, with its peak written above it.
fn rate_plot(ui: &mut egui::Ui, history: &VecDeque<f64>) {
    let peak = history.iter().copied().fold(0.0f64, f64::max);
    let last = history.back().copied().unwrap_or(0.0);
    ui.label(format!("|dq/dt| now {last:.3}, peak {peak:.3} (blows up near a singularity)"));
    let (rect, _) = ui.allocate_exact_size(egui::vec2(ui.available_width().min(320.0), 90.0), egui::Sense::hover());
    let painter = ui.painter_at(rect);
    painter.rect_filled(rect, 2.0, ui.visuals().extreme_bg_color);
    if history.len() < 2 || peak <= 0.0 {
        return;
    }
    let n = (history.len() - 1) as f32;
    let points: Vec<egui::Pos2> = history
        .iter()
        .enumerate()
        .map(|(i, v)| {
            let x = rect.left() + rect.width() * i as f32 / n;
            let y = rect.bottom() - rect.height() * (v / peak) as f32 * 0.95;
            egui::pos2(x, y)
        })
        .collect();
    painter.add(egui::Shape::line(points, egui::Stroke::new(1.5, ui.visuals().selection.bg_fill)));
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_tool_reaches_a_dragged_target_without_inverse_kinematics() {
        for robot in ["puma560", "ur5", "planar2r", "scara"] {
            let mut app = JaclabApp::headless().unwrap();
            app.load_robot(robot);
            let start = app.robot.chain.base_from_tool(&app.state.q).unwrap().translation.vector;
            // Inwards (towards the base axis) and sideways: inside every arm's workspace. (An
            // unreachable target drives the arm into its boundary singularity instead.)
            let radial = nalgebra::Vector3::new(start.x, start.y, 0.0).normalize();
            let sideways = nalgebra::Vector3::z().cross(&radial);
            let target = Point3::from(start - radial * 0.05 + sideways * 0.04);
            app.set_rate_target(Some(target));
            assert!(app.rate_active());
            let mut steps = 0;
            while app.rate_active() && steps < 400 {
                app.rate_step(0.02).unwrap();
                steps += 1;
            }
            let end = app.robot.chain.base_from_tool(&app.state.q).unwrap().translation.vector;
            assert!(
                (end - target.coords).norm() <= TARGET_REACHED,
                "{robot}: {} after {steps}",
                (end - target.coords).norm()
            );
            assert!(!app.rate_active(), "{robot}: motion stops at the target (no idle repaint)");
            let peak = app.rate.history.iter().copied().fold(0.0, f64::max);
            assert!(peak > 0.0 && peak.is_finite());
        }
    }

    #[test]
    fn an_unreachable_target_stalls_and_stops_the_motion() {
        let mut app = JaclabApp::headless().unwrap();
        app.load_robot("planar2r");
        app.rate.damped = true;
        // Three metres out: beyond the 2 m reach of the arm.
        app.set_rate_target(Some(Point3::new(3.0, 0.5, 0.0)));
        let mut steps = 0;
        while app.rate_active() && steps < 2000 {
            app.rate_step(0.02).unwrap();
            steps += 1;
        }
        assert!(!app.rate_active(), "motion stops (no endless repaint) after {steps} steps");
        assert_eq!(app.rate.stalled_at, app.rate.target);
        let tool = app.robot.chain.base_from_tool(&app.state.q).unwrap().translation.vector;
        assert!((tool.norm() - 2.0).abs() < 1e-2, "the arm stretched towards it: |p| = {}", tool.norm());
        // Moving the target starts it again.
        app.set_rate_target(Some(Point3::new(1.0, 0.5, 0.0)));
        assert!(app.rate_active());
    }
    /// Every joint finite, inside its limits, and moved at most [`MAX_JOINT_STEP`] per step.
    fn drive(app: &mut JaclabApp, steps: usize) {
        for step in 0..steps {
            let before = app.state.q.clone();
            app.rate_step(0.05).unwrap();
            let q = &app.state.q;
            assert!(q.iter().all(|x| x.is_finite()), "step {step}: {q:?}");
            for ((a, b), dof) in before.iter().zip(q).zip(app.robot.chain.dofs()) {
                assert!((a - b).abs() <= MAX_JOINT_STEP + 1e-12, "step {step}: {a} → {b}");
                if let Some(l) = dof.limits {
                    assert!(l.lower <= *b && *b <= l.upper, "step {step}: {b} outside {l:?}");
                }
            }
        }
    }

    #[test]
    fn straight_through_the_stretched_singularity_with_the_pseudo_inverse() {
        // The two-link arm pulled outward along its own line: it stretches to q2 = 0, where the
        // pseudo-inverse's rates grow without bound, and is pulled on for many steps.
        let mut app = JaclabApp::headless().unwrap();
        app.load_robot("planar2r");
        app.state.q = vec![0.0, 0.6];
        app.rate.twist = [0.2, 0.0, 0.0, 0.0, 0.0, 0.0];
        drive(&mut app, 2000);
        assert!(app.state.q[1].abs() < 0.3, "the arm reached the stretched pose: {:?}", app.state.q);
        // Through the UR5's wrist singularity (q5 = 0) with an angular twist, and back.
        app.load_robot("ur5");
        app.state.q = vec![0.1, -1.0, 1.0, -0.8, 0.3, 0.4];
        app.rate.twist = [0.0, 0.0, 0.0, 0.3, -0.2, 0.1];
        drive(&mut app, 1000);
        app.rate.twist = [0.0, 0.0, 0.0, -0.3, 0.2, -0.1];
        drive(&mut app, 1000);
    }

    #[test]
    fn target_mode_out_of_reach_stays_finite() {
        let mut app = JaclabApp::headless().unwrap();
        app.load_robot("puma560");
        for target in [Point3::new(5.0, 0.0, 0.0), Point3::new(0.0, 0.0, 3.0), Point3::new(0.0, 0.0, 0.0)] {
            app.set_rate_target(Some(target));
            app.rate.stalled_at = None;
            drive(&mut app, 1000);
        }
    }
}
