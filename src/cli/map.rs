//! `jaclab map` (a manipulability map over two joints, with the singular curves) and
//! `jaclab workspace` (tool positions of sampled joint values with a dexterity measure).

use std::path::PathBuf;

use clap::{Args, ValueEnum};
use serde_json::{Value, json};

use super::{CliError, Loaded, Printed, RobotArgs, RowsArg, SourceArgs, load, load_source, parse_number};
use crate::kinematics::dexterity::Measure;
use crate::kinematics::joint_map::{JointMap, MAX_MAP_SIZE, MapError, MapSpec};
use crate::kinematics::workspace::CloudSpec;
use crate::kinematics::{Chain, DEFAULT_RANK_TOLERANCE, RowSet};
use crate::robots;

/// The measures, as the command line spells them.
#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum MeasureArg {
    /// sqrt(det(J Jᵀ)), the product of the singular values.
    Manipulability,
    /// The smallest singular value.
    SigmaMin,
    /// σ_max / σ_min (infinite at a singular pose).
    Condition,
    /// log10 of the manipulability.
    LogManipulability,
}

impl From<MeasureArg> for Measure {
    fn from(m: MeasureArg) -> Self {
        match m {
            MeasureArg::Manipulability => Measure::Manipulability,
            MeasureArg::SigmaMin => Measure::SigmaMin,
            MeasureArg::Condition => Measure::Condition,
            MeasureArg::LogManipulability => Measure::LogManipulability,
        }
    }
}

/// What is measured, on which rows, with which rank tolerance (`map` and `workspace`).
#[derive(Args, Debug)]
pub(super) struct MeasureArgs {
    /// The measure at each cell or sample.
    #[arg(long, value_enum, default_value_t = MeasureArg::Manipulability)]
    measure: MeasureArg,
    /// Rows of the geometric Jacobian.
    #[arg(long, value_enum, default_value_t = RowsArg::All)]
    rows: RowsArg,
    /// Rank tolerance (the condition number is infinite where σ_min ≤ tol).
    #[arg(long, allow_hyphen_values = true, default_value_t = DEFAULT_RANK_TOLERANCE)]
    tol: f64,
}

#[derive(Args, Debug)]
pub(super) struct MapArgs {
    #[command(flatten)]
    robot: RobotArgs,
    /// The two joints, x then y: numbers 1…n (as q1…qn) or joint names, e.g. 2,3.
    #[arg(long)]
    joints: String,
    /// LO:HI,LO:HI for x and y (default: the joint limits, or -pi:pi).
    #[arg(long, allow_hyphen_values = true)]
    range: Option<String>,
    /// Samples per side: N or WxH (2 to 2048).
    #[arg(long, default_value = "256")]
    size: String,
    #[command(flatten)]
    measured: MeasureArgs,
    /// The output: .png (viridis, singular curves, colour bar), .json or .csv (values only).
    #[arg(long)]
    out: PathBuf,
}

#[derive(Args, Debug)]
pub(super) struct WorkspaceArgs {
    #[command(flatten)]
    robot: SourceArgs,
    /// Number of samples.
    #[arg(long, default_value_t = 10_000)]
    samples: usize,
    /// Seed of the sampler (the same seed gives the same cloud).
    #[arg(long, default_value_t = 1)]
    seed: u64,
    #[command(flatten)]
    measured: MeasureArgs,
    /// Output format.
    #[arg(long, value_enum, default_value_t = CloudFormat::Csv)]
    format: CloudFormat,
}

/// Output formats of `workspace`.
#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum CloudFormat {
    /// x,y,z,measure,q1…qn per line.
    Csv,
    /// One JSON object.
    Json,
}

/// A joint given as a number `1…n` or a name.
fn joint_index(chain: &Chain, token: &str) -> Result<usize, CliError> {
    let token = token.trim();
    if let Some(i) = chain.dofs().iter().position(|d| d.name == token) {
        return Ok(i);
    }
    match token.parse::<usize>() {
        Ok(i) if (1..=chain.dof_count()).contains(&i) => Ok(i - 1),
        Ok(i) => Err(MapError::NoSuchJoint { index: i, count: chain.dof_count() }.into()),
        Err(_) => Err(CliError::UnknownJoint { name: token.to_owned(), known: chain.dof_names().join(", ") }),
    }
}

fn parse_range(text: &str) -> Result<[(f64, f64); 2], CliError> {
    let bad = || CliError::BadRange { text: text.to_owned() };
    let parts: Vec<&str> = text.split(',').collect();
    if parts.len() != 2 {
        return Err(bad());
    }
    let mut out = [(0.0, 0.0); 2];
    for (slot, part) in out.iter_mut().zip(parts) {
        let (lo, hi) = part.split_once(':').ok_or_else(bad)?;
        *slot = (parse_number("--range", lo)?, parse_number("--range", hi)?);
    }
    Ok(out)
}

fn parse_size(text: &str) -> Result<(usize, usize), CliError> {
    let bad = || CliError::OutOfRange {
        what: "--size",
        allowed: "N or WxH with 2 to 2048 samples per side",
        value: text.to_owned(),
    };
    let (w, h) = match text.split_once(['x', 'X']) {
        Some((w, h)) => (w.trim().parse().map_err(|_| bad())?, h.trim().parse().map_err(|_| bad())?),
        None => {
            let n = text.trim().parse().map_err(|_| bad())?;
            (n, n)
        }
    };
    if !(2..=MAX_MAP_SIZE).contains(&w) || !(2..=MAX_MAP_SIZE).contains(&h) {
        return Err(MapError::Size { width: w, height: h }.into());
    }
    Ok((w, h))
}

/// Finite numbers as numbers, the rest as `null` (JSON has no infinity).
fn number(v: f64) -> Value {
    if v.is_finite() { json!(v) } else { Value::Null }
}

/// The map as JSON (keys of the contract, plus `q`, `tolerance`, `curves_from`).
pub fn map_json(chain: &Chain, map: &JointMap) -> String {
    let names = chain.dof_names();
    let axis = |dof: usize, values: &[f64]| json!({"joint": names[dof], "index": dof + 1, "values": values});
    let width = map.spec.width;
    let values: Vec<Value> =
        map.values.chunks(width).map(|row| Value::Array(row.iter().map(|v| number(*v)).collect())).collect();
    let object = json!({
        "robot": chain.name(),
        "joints": names,
        "rows": map.spec.rows.labels(),
        "measure": map.spec.measure.name(),
        "q": map.q,
        "tolerance": map.spec.tolerance,
        "x": axis(map.spec.x, &map.xs),
        "y": axis(map.spec.y, &map.ys),
        "values": values,
        "singular_curves": map.singular_curves,
        "curves_from": map.curves.describe(),
    });
    let mut text = serde_json::to_string_pretty(&object).unwrap_or_default();
    text.push('\n');
    text
}

/// The map as CSV: a header `y\x,x₀,x₁,…`, then one line per y value.
fn map_csv(chain: &Chain, map: &JointMap) -> String {
    let names = chain.dof_names();
    let mut out = format!("{}\\{}", names[map.spec.y], names[map.spec.x]);
    for x in &map.xs {
        out.push_str(&format!(",{x:?}"));
    }
    out.push('\n');
    for (y, row) in map.ys.iter().zip(map.values.chunks(map.spec.width)) {
        out.push_str(&format!("{y:?}"));
        for v in row {
            out.push_str(&format!(",{v:?}"));
        }
        out.push('\n');
    }
    out
}

pub(super) fn run_map(args: &MapArgs) -> Result<Printed, CliError> {
    let Loaded { robot, q } = load(&args.robot, robots::load_kinematics)?;
    let chain = &robot.chain;
    let tokens: Vec<&str> = args.joints.split(',').collect();
    if tokens.len() != 2 {
        return Err(CliError::OutOfRange { what: "--joints", allowed: "two joints I,J", value: args.joints.clone() });
    }
    let (x, y) = (joint_index(chain, tokens[0])?, joint_index(chain, tokens[1])?);
    let ranges = args.range.as_deref().map(parse_range).transpose()?;
    let (width, height) = parse_size(&args.size)?;
    let spec = MapSpec {
        x,
        y,
        x_range: ranges.map(|r| r[0]),
        y_range: ranges.map(|r| r[1]),
        width,
        height,
        measure: args.measured.measure.into(),
        rows: RowSet::from(args.measured.rows),
        tolerance: args.measured.tol,
    };
    let extension = args.out.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
    if !matches!(extension.as_deref(), Some("png" | "json" | "csv")) {
        return Err(CliError::OutOfRange {
            what: "--out",
            allowed: "a .png, .json or .csv file",
            value: args.out.display().to_string(),
        });
    }
    let map = chain.joint_map(&q, &spec)?;
    let bytes = match extension.as_deref() {
        Some("png") => {
            let cells = (512 / width.max(height)).max(1);
            crate::render::map_image::map_image(&map, cells, Some([q[x], q[y]])).png()?
        }
        Some("json") => map_json(chain, &map).into_bytes(),
        _ => map_csv(chain, &map).into_bytes(),
    };
    std::fs::write(&args.out, bytes).map_err(|source| CliError::WriteFile { path: args.out.clone(), source })?;
    let names = chain.dof_names();
    let text = format!(
        "wrote {} ({}×{} {} over {} and {}; {} singular curve{}; {})\n",
        args.out.display(),
        width,
        height,
        map.spec.measure.name(),
        names[x],
        names[y],
        map.singular_curves.len(),
        if map.singular_curves.len() == 1 { "" } else { "s" },
        map.curves.describe()
    );
    Ok(Printed { text, warnings: robot.notes })
}

pub(super) fn run_workspace(args: &WorkspaceArgs) -> Result<Printed, CliError> {
    let robot = load_source(&args.robot, robots::load_kinematics)?;
    let chain = &robot.chain;
    let spec = CloudSpec {
        samples: args.samples,
        seed: args.seed,
        measure: args.measured.measure.into(),
        rows: RowSet::from(args.measured.rows),
        tolerance: args.measured.tol,
    };
    let cloud = chain.workspace_cloud(&spec)?;
    let names = chain.dof_names();
    let text = match args.format {
        CloudFormat::Csv => {
            let mut out = format!("x,y,z,{},{}\n", spec.measure.name(), names.join(","));
            for p in &cloud {
                out.push_str(&format!("{:?},{:?},{:?},{:?}", p.position.x, p.position.y, p.position.z, p.value));
                for v in &p.q {
                    out.push_str(&format!(",{v:?}"));
                }
                out.push('\n');
            }
            out
        }
        CloudFormat::Json => {
            let points: Vec<Value> = cloud
                .iter()
                .map(|p| json!({"position": [p.position.x, p.position.y, p.position.z], "value": number(p.value), "q": p.q}))
                .collect();
            let object = json!({
                "robot": chain.name(),
                "joints": names,
                "rows": spec.rows.labels(),
                "measure": spec.measure.name(),
                "samples": spec.samples,
                "seed": spec.seed,
                "tolerance": spec.tolerance,
                "ranges": chain.dofs().iter().map(|d| {
                    let (lo, hi) = crate::kinematics::joint_map::default_range(d);
                    json!([lo, hi])
                }).collect::<Vec<_>>(),
                "points": points,
            });
            let mut text = serde_json::to_string_pretty(&object).unwrap_or_default();
            text.push('\n');
            text
        }
    };
    Ok(Printed { text, warnings: robot.notes })
}
