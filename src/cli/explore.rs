//! `jaclab snap` (the nearest singular pose) and `jaclab nullspace` (self-motion that keeps the
//! tool still).

use clap::{Args, ValueEnum};
use serde_json::{Value, json};

use super::{CliError, Loaded, Printed, RobotArgs, RowsArg, load};
use crate::kinematics::self_motion::{SelfMotionOptions, Stop};
use crate::kinematics::snap::SnapOptions;
use crate::kinematics::{AnalysisOptions, DEFAULT_RANK_TOLERANCE, RowSet};
use crate::robots;

#[derive(Args, Debug)]
pub(super) struct SnapArgs {
    #[command(flatten)]
    robot: RobotArgs,
    /// Rows of the geometric Jacobian that must lose rank.
    #[arg(long, value_enum, default_value_t = RowsArg::All)]
    rows: RowsArg,
    /// A pose is singular where σ_min is at most this.
    #[arg(long, allow_hyphen_values = true, default_value_t = DEFAULT_RANK_TOLERANCE)]
    tol: f64,
    /// Output format.
    #[arg(long, value_enum, default_value_t = super::ListFormat::Table)]
    format: super::ListFormat,
}

#[derive(Args, Debug)]
pub(super) struct NullspaceArgs {
    #[command(flatten)]
    robot: RobotArgs,
    /// The task rows held still: all (the tool pose), linear (its position) or angular.
    #[arg(long, value_enum, default_value_t = RowsArg::All)]
    rows: RowsArg,
    /// Number of steps.
    #[arg(long, default_value_t = 200)]
    steps: usize,
    /// Joint-space length of a step (rad, m).
    #[arg(long, allow_hyphen_values = true, default_value_t = 0.01)]
    step: f64,
    /// Which way along the first null-space direction: 1 or -1.
    #[arg(long, allow_hyphen_values = true, default_value_t = 1)]
    direction: i32,
    /// Output format.
    #[arg(long, value_enum, default_value_t = PathFormat::Json)]
    format: PathFormat,
}

/// Output formats of `nullspace`.
#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum PathFormat {
    /// One JSON object.
    Json,
    /// One row per pose, joint names as the header.
    Csv,
}

/// The longest walk `nullspace` takes (its output grows with it).
const MAX_STEPS: usize = 100_000;

pub(super) fn run_snap(args: &SnapArgs) -> Result<Printed, CliError> {
    let Loaded { robot, q } = load(&args.robot, robots::load_kinematics)?;
    let chain = &robot.chain;
    let rows = RowSet::from(args.rows);
    let options = SnapOptions { rows, tolerance: args.tol, ..Default::default() };
    let snap = chain.nearest_singularity(&q, &options)?.ok_or(CliError::NoSingularity { rows: rows.name() })?;
    let analysis = chain.analyze(&snap.q, &AnalysisOptions { rows, rank_tolerance: args.tol, ..Default::default() })?;
    let report = crate::report::AnalysisReport { chain, q: &snap.q, analysis: &analysis };
    let full: Value = serde_json::from_str(&report.json()).unwrap_or(Value::Null);
    let text = match args.format {
        super::ListFormat::Json => {
            let mut object = json!({
                "robot": chain.name(),
                "joints": chain.dof_names(),
                "rows": rows.labels(),
                "tolerance": args.tol,
                "q_start": q,
                "q": snap.q,
                "distance": snap.distance,
                "iterations": snap.iterations,
            });
            for key in ["singular_values", "rank", "lost_directions", "null_space", "patterns"] {
                object[key] = full[key].clone();
            }
            let mut text = serde_json::to_string_pretty(&object).unwrap_or_default();
            text.push('\n');
            text
        }
        super::ListFormat::Table => {
            let names = chain.dof_names();
            let list =
                |v: &[f64]| names.iter().zip(v).map(|(n, x)| format!("{n}={x:.6}")).collect::<Vec<_>>().join(" ");
            format!(
                "robot       {}\nrows        {} [{}], singular where σ_min ≤ {:e}\nfrom        {}\nnearest     {}\ndistance    {:.6} (rad, m; Euclidean in joint space)\n\n{}",
                chain.name(),
                rows.name(),
                rows.labels().join(", "),
                args.tol,
                list(&q),
                list(&snap.q),
                snap.distance,
                report.table()
            )
        }
    };
    Ok(Printed { text, warnings: robot.notes })
}

pub(super) fn run_nullspace(args: &NullspaceArgs) -> Result<Printed, CliError> {
    let Loaded { robot, q } = load(&args.robot, robots::load_kinematics)?;
    let chain = &robot.chain;
    if args.steps > MAX_STEPS {
        return Err(CliError::OutOfRange { what: "--steps", allowed: "at most 100000", value: args.steps.to_string() });
    }
    if args.direction != 1 && args.direction != -1 {
        return Err(CliError::OutOfRange {
            what: "--direction",
            allowed: "1 or -1",
            value: args.direction.to_string(),
        });
    }
    let rows = RowSet::from(args.rows);
    let options = SelfMotionOptions {
        rows,
        steps: args.steps,
        step: args.step,
        direction: f64::from(args.direction),
        ..Default::default()
    };
    let walk = chain.self_motion(&q, &options)?;
    let stopped = match &walk.stopped {
        None => Value::Null,
        Some(Stop::JointLimit(name)) => json!(format!("joint-limit: {name}")),
        Some(Stop::Singular) => json!("singular"),
    };
    let text = match args.format {
        PathFormat::Json => {
            let object = json!({
                "robot": chain.name(),
                "joints": chain.dof_names(),
                "rows": rows.labels(),
                "q": walk.q,
                "tool_drift": {"position": walk.position_drift, "orientation": walk.orientation_drift},
                "path_length": walk.path_length,
                "stopped": stopped,
            });
            let mut text = serde_json::to_string_pretty(&object).unwrap_or_default();
            text.push('\n');
            text
        }
        PathFormat::Csv => {
            let mut out = chain.dof_names().join(",");
            out.push('\n');
            for pose in &walk.q {
                out.push_str(&pose.iter().map(|x| format!("{x:?}")).collect::<Vec<_>>().join(","));
                out.push('\n');
            }
            out
        }
    };
    let mut warnings = robot.notes;
    if let Some(reason) = stopped.as_str() {
        warnings.push(format!("stopped after {} steps: {reason}", walk.q.len() - 1));
    }
    Ok(Printed { text, warnings })
}
