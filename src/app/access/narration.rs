//! What the app says to a screen reader as things change (PhET's "interactive description"): the
//! rank dropping or returning, a lesson step, an answer's result, a robot loaded or refused, in
//! the polite live region; and the description of the 3-D view, which follows the state.

use super::Announcer;
use crate::app::JaclabApp;
use crate::kinematics::SingularityAnalysis;
use crate::kinematics::patterns::{PatternKind, SingularityPattern};

/// What is compared from one frame to the next.
#[derive(Debug, Clone, PartialEq, Default)]
struct Said {
    robot: String,
    rank: Option<(usize, usize, Vec<SingularityPattern>)>,
    step: Option<(usize, usize)>,
    verdict: Option<(bool, String)>,
    error: Option<String>,
}

/// The narrator: what was said last, and the live region's messages.
#[derive(Debug, Clone, Default)]
pub struct Narrator {
    last: Option<Said>,
    /// The live region's messages.
    pub announcer: Announcer,
}

/// `1`, `1 and 2`, `1, 2 and 3`.
fn listing(items: &[String]) -> String {
    match items {
        [] => String::new(),
        [one] => one.clone(),
        [rest @ .., last] => format!("{} and {last}", rest.join(", ")),
    }
}

/// A pattern in words: "joints 4 and 6 collinear".
pub fn pattern_words(pattern: &SingularityPattern) -> String {
    let joints: Vec<String> = pattern.joints.iter().map(|j| (j + 1).to_string()).collect();
    let what = match pattern.kind {
        PatternKind::CollinearRevolute => "collinear",
        PatternKind::ParallelCoplanar => "parallel and in one plane",
        PatternKind::FourIntersecting => "through one point",
        PatternKind::FourParallel => "parallel",
    };
    format!("joints {} {what}", listing(&joints))
}

/// The rank and its reasons in words: "rank 5 of 6: joints 4 and 6 collinear, a wrist
/// singularity", or "rank 6 of 6: regular".
pub fn rank_words(a: &SingularityAnalysis, full: usize) -> String {
    if !a.singular {
        return format!("rank {} of {full}: regular", a.rank);
    }
    let mut reasons: Vec<String> = a.patterns.iter().map(pattern_words).collect();
    if let Some(w) = a.wrist {
        let within = |joints: &[usize], set: &[usize]| !joints.is_empty() && joints.iter().all(|j| set.contains(j));
        let arm: Vec<usize> = (0..w.joints[0]).collect();
        if a.patterns.iter().any(|p| within(&p.joints, &w.joints)) {
            reasons.push("a wrist singularity".to_owned());
        } else if a.patterns.iter().any(|p| within(&p.joints, &arm)) {
            reasons.push("an arm singularity".to_owned());
        }
    }
    if reasons.is_empty() {
        reasons.push("a singular pose".to_owned());
    }
    format!("rank {} of {full}: {}", a.rank, reasons.join(", "))
}

impl JaclabApp {
    /// The rank sentence of the current pose, or `None` when it has no analysis.
    fn rank_now(&self) -> Option<(usize, usize, Vec<SingularityPattern>, String)> {
        let a = self.analysis().ok()?;
        let full = a.rows.labels().len().min(self.robot.chain.dof_count());
        let words = rank_words(&a, full);
        Some((a.rank, full, a.patterns.clone(), words))
    }

    /// Compares the state with the last frame's and asks the live region to say what changed;
    /// returns the seconds until a waiting message may be said (a repaint is due then).
    pub(in crate::app) fn narrate(&mut self, now: f64) -> Option<f64> {
        let rank = self.rank_now();
        let said = Said {
            robot: format!("{} {}", self.robot.chain.name(), self.robot.chain.dof_count()),
            rank: rank.as_ref().map(|(r, f, p, _)| (*r, *f, p.clone())),
            step: self.lesson.as_ref().map(|l| (l.step, l.lesson.len())),
            verdict: self.lesson.as_ref().and_then(|l| l.verdict.as_ref()).map(|v| (v.correct, v.explanation.clone())),
            error: self.error.clone(),
        };
        if let Some(last) = self.narrator.last.take() {
            let mut messages = Vec::new();
            if said.robot != last.robot {
                messages.push(format!("{} loaded: {} joints", self.robot.chain.name(), self.robot.chain.dof_count()));
            }
            if said.error != last.error
                && let Some(e) = &said.error
            {
                messages.push(e.clone());
            }
            if said.step != last.step
                && let (Some((step, steps)), Some(run)) = (said.step, &self.lesson)
            {
                let title = run.lesson.steps.get(step - 1).map(|s| s.title.as_str()).unwrap_or_default();
                messages.push(format!("lesson step {step} of {steps}: {title}"));
            }
            if said.verdict != last.verdict
                && let Some((correct, explanation)) = &said.verdict
            {
                messages.push(format!("{} {explanation}", if *correct { "Correct." } else { "Not right." }));
            }
            if said.rank != last.rank
                && let Some((_, _, _, words)) = &rank
            {
                let again = last.rank.as_ref().is_some_and(|(r, f, _)| r < f) && words.ends_with("regular");
                messages.push(if again { format!("{words} again") } else { words.clone() });
            }
            if !messages.is_empty() {
                self.narrator.announcer.say(messages.join(". "));
            }
        }
        self.narrator.last = Some(said);
        self.narrator.announcer.tick(now)
    }

    /// The 3-D view in words: the robot and its pose, where the tool is, which joints are lit
    /// and why, and the velocity ellipsoid's longest and shortest axes.
    /// `analysis` is the current pose's (the view's own, computed once per frame).
    pub(in crate::app) fn view_description(&self, analysis: Option<&SingularityAnalysis>) -> String {
        let chain = &self.robot.chain;
        let mut out = format!("3-D view of {} ({} joints).", chain.name(), chain.dof_count());
        let pose: Vec<String> = chain
            .dofs()
            .iter()
            .zip(&self.state.q)
            .map(|(d, q)| {
                let unit = match d.kind {
                    crate::kinematics::JointKind::Revolute => "rad",
                    crate::kinematics::JointKind::Prismatic => "m",
                };
                format!("{} {q:.2} {unit}", d.name)
            })
            .collect();
        out.push_str(&format!(" Pose: {}.", pose.join(", ")));
        if let Ok(g) = chain.base_from_tool(&self.state.q) {
            let p = g.translation.vector;
            out.push_str(&format!(" Tool at x {:.3}, y {:.3}, z {:.3} m in the base frame.", p.x, p.y, p.z));
        }
        if let Some(c) = self.hovered_column.or(self.lit_column)
            && let Some(name) = chain.dof_names().get(c)
        {
            out.push_str(&format!(" Lit: joint {} ({name}), column {} of the Jacobian.", c + 1, c + 1));
        }
        if let Some(a) = analysis {
            if !a.patterns.is_empty() {
                let words: Vec<String> = a.patterns.iter().map(pattern_words).collect();
                out.push_str(&format!(" Outlined and labelled in the view: {}.", words.join("; ")));
            }
            let e = a.ellipsoids.linear_velocity;
            let axis = |i: usize| {
                let v = e.axes.column(i);
                format!("{:.3} m/s along ({:.2}, {:.2}, {:.2})", e.semi_axes[i], v.x, v.y, v.z)
            };
            out.push_str(&format!(
                " Velocity ellipsoid per unit joint speed: longest axis {}, shortest {}.",
                axis(0),
                axis(2)
            ));
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn joints_are_listed_as_people_say_them() {
        let p = SingularityPattern { kind: PatternKind::CollinearRevolute, joints: vec![3, 5] };
        assert_eq!(pattern_words(&p), "joints 4 and 6 collinear");
        let p = SingularityPattern { kind: PatternKind::ParallelCoplanar, joints: vec![1, 2, 3] };
        assert_eq!(pattern_words(&p), "joints 2, 3 and 4 parallel and in one plane");
    }
}
