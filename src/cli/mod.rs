//! The `jaclab` command line: `robots`, `jacobian`, `analyze`, `snap`, `nullspace`, `map`,
//! `workspace`, `render`, `lesson`, `gui`.
//!
//! Every subcommand builds its whole output before printing, so bad input prints one line on
//! stderr, nothing on stdout, and exits with status 1. The batch mode of `analyze` and
//! `jacobian` (`--q-file`) streams instead: one line per pose, as it goes ([`batch`]).

mod batch;
mod explore;
mod lesson;
mod map;
mod parse;
mod render;

use std::io::Write;
use std::process::ExitCode;

use clap::{Args, Parser, Subcommand, ValueEnum};

use crate::kinematics::conventions::RowOrder;
use crate::kinematics::jacobian::GeometricReference;
use crate::kinematics::{
    AnalysisOptions, DEFAULT_GEOMETRY_TOLERANCE, DEFAULT_RANK_TOLERANCE, DEFAULT_REPRESENTATION_TOLERANCE,
    JacobianKind, KinematicsError, ReferenceFrame, RowSet,
};
use crate::robots::{self, RobotError};

pub use parse::{parse_number, parse_params, parse_vector};

/// Errors of the command line (each printed as one line).
#[derive(Debug, thiserror::Error)]
pub enum CliError {
    /// Choosing or loading the robot failed.
    #[error(transparent)]
    Robot(#[from] RobotError),
    /// The kinematics refused the input.
    #[error(transparent)]
    Kinematics(#[from] KinematicsError),
    /// A number list could not be parsed.
    #[error("{what}: cannot read '{text}' as a number (use decimals such as -0.5, or pi/2, 2*pi/3, 90deg)")]
    BadNumber {
        /// Which option.
        what: &'static str,
        /// The token.
        text: String,
    },
    /// A vector option has the wrong number of entries.
    #[error("{what}: expected {expected} comma-separated numbers, got {got}")]
    WrongLength {
        /// Which option.
        what: &'static str,
        /// Expected count.
        expected: usize,
        /// Given count.
        got: usize,
    },
    /// A `--param` entry is not `name=value`.
    #[error("--param: expected name=value[,name=value...], got '{text}'")]
    BadParam {
        /// The entry.
        text: String,
    },
    /// Drawing failed.
    #[error(transparent)]
    Render(#[from] crate::render::RenderError),
    /// The native window could not be opened.
    #[error("cannot open the app window: {reason}")]
    Gui {
        /// eframe's reason.
        reason: String,
    },
    /// `--show twist` (or point-velocity, frame-twists) without `--qdot`.
    #[error("--show twist, point-velocity and frame-twists need joint rates: add --qdot D1,D2,...")]
    MissingQdot,
    /// `--build-step` out of range.
    #[error("--build-step {step}: the {kind} Jacobian of this robot is built in steps 1 to {steps}")]
    BuildStep {
        /// The step asked for.
        step: usize,
        /// How many there are.
        steps: usize,
        /// The kind.
        kind: &'static str,
    },
    /// An option outside what it accepts.
    #[error("{what} must be {allowed}, got {value}")]
    OutOfRange {
        /// The option.
        what: &'static str,
        /// What it accepts.
        allowed: &'static str,
        /// What was given.
        value: String,
    },
    /// `snap` found no singular pose.
    #[error(
        "no singular pose of the {rows} rows within the joint limits (the Jacobian keeps its rank everywhere searched)"
    )]
    NoSingularity {
        /// The rows.
        rows: &'static str,
    },
    /// The map refused its joints, ranges or size.
    #[error(transparent)]
    Map(#[from] crate::kinematics::joint_map::MapError),
    /// A joint named that is not in the chain.
    #[error("no joint '{name}' in the chain (joints: {known}; or give numbers 1…n)")]
    UnknownJoint {
        /// The name given.
        name: String,
        /// The chain's joints.
        known: String,
    },
    /// `--range` is not `LO:HI,LO:HI`.
    #[error("--range: expected LO:HI,LO:HI (e.g. -pi:pi,-1.5:1.5), got '{text}'")]
    BadRange {
        /// The text given.
        text: String,
    },
    /// A lesson could not be read or rendered.
    #[error(transparent)]
    Lesson(#[from] crate::lesson::LessonError),
    /// An output file could not be written.
    #[error("cannot write '{path}': {source}")]
    WriteFile {
        /// The file.
        path: std::path::PathBuf,
        /// Why.
        #[source]
        source: std::io::Error,
    },
    /// Writing the output failed.
    #[error("cannot write output: {0}")]
    Output(#[from] std::io::Error),
    /// An input file could not be read.
    #[error("cannot read '{path}': {source}")]
    ReadFile {
        /// The file (`-`: standard input).
        path: std::path::PathBuf,
        /// Why.
        #[source]
        source: std::io::Error,
    },
    /// A line of `--q-file` that could not be used (the run stops there).
    #[error("--q-file {0}")]
    Batch(#[from] batch::BadLine),
    /// An output format that does not fit `--q` / `--q-file`.
    #[error(transparent)]
    Format(#[from] FormatMismatch),
    /// `--keep-going` met bad lines (each reported as it came).
    #[error("--q-file: {bad} bad lines (reported above); the {written} good poses were written")]
    BadLines {
        /// How many lines were bad.
        bad: usize,
        /// How many poses were written.
        written: usize,
    },
}

#[derive(Parser, Debug)]
#[command(
    name = "jaclab",
    version,
    about = "Jacobian Lab: manipulator Jacobians, singularities and resolved-rate motion",
    long_about = "Jacobian Lab: manipulator Jacobians, singularities and resolved-rate motion.\n\
                  Rows are [v; w] (linear first); radians and metres."
)]
struct Cli {
    /// Without a subcommand, opens the interactive app (as `jaclab gui`).
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// List the built-in robots and their parameters.
    Robots {
        /// Output format.
        #[arg(long, value_enum, default_value_t = ListFormat::Table)]
        format: ListFormat,
    },
    /// Print a Jacobian at a configuration.
    Jacobian(JacobianArgs),
    /// Singularity analysis of the geometric Jacobian at a configuration.
    Analyze(AnalyzeArgs),
    /// The nearest singular pose in joint space, within the joint limits.
    Snap(explore::SnapArgs),
    /// Self-motion: the joints move along the null space while the tool stays put.
    Nullspace(explore::NullspaceArgs),
    /// A manipulability map over two joints (the others at --q), with the singular curves:
    /// PNG, JSON or CSV.
    Map(map::MapArgs),
    /// Tool positions of sampled joint values, each with a dexterity measure (CSV or JSON).
    Workspace(map::WorkspaceArgs),
    /// Render the robot to a PNG (headless GPU).
    Render(render::RenderArgs),
    /// Render every step of a lesson to DIR/step-NN.png plus DIR/index.html (an offline
    /// handout).
    Lesson(lesson::LessonArgs),
    /// Open the interactive app in a native window.
    Gui,
}

#[derive(Args, Debug)]
struct RobotArgs {
    #[command(flatten)]
    source: SourceArgs,
    /// Joint values, comma separated (radians / metres; pi/2, 30deg also accepted).
    #[arg(long, allow_hyphen_values = true)]
    q: String,
}

/// Which robot: the options every subcommand shares (those with a pose add `--q`).
#[derive(Args, Debug)]
struct SourceArgs {
    /// A built-in robot (see `jaclab robots`), a .urdf file, a folder or .zip holding URDFs and
    /// meshes, or a robot definition .json (DH table or screw list).
    #[arg(long)]
    robot: String,
    /// Built-in parameter overrides, name=value[,name=value...] (repeatable).
    #[arg(long, allow_hyphen_values = true)]
    param: Vec<String>,
    /// Folder or .zip: the URDF inside it, e.g. urdf/ur5_robot.urdf (default: the one nearest
    /// the top, then by name).
    #[arg(long)]
    urdf: Option<String>,
    /// URDF: the base link of the chain (default: the root link).
    #[arg(long)]
    base: Option<String>,
    /// URDF: the tip link (default: the end of the longest movable chain).
    #[arg(long)]
    tip: Option<String>,
}

/// The robot and either one pose (`--q`) or a file of them (`--q-file`, the batch mode).
#[derive(Args, Debug)]
struct PoseArgs {
    #[command(flatten)]
    source: SourceArgs,
    /// Joint values, comma separated (radians / metres; pi/2, 30deg also accepted).
    #[arg(long, allow_hyphen_values = true, required_unless_present = "q_file", conflicts_with = "q_file")]
    q: Option<String>,
    /// Batch: a CSV of poses, one per line (joint values in the chain's order, or under a
    /// header line of joint names), or - for standard input. Prints one line per pose (CSV with
    /// a header, or JSON Lines), streaming.
    #[arg(long, value_name = "POSES.csv")]
    q_file: Option<String>,
    /// Batch: worker threads (default: all cores).
    #[arg(long, requires = "q_file")]
    threads: Option<usize>,
    /// Batch: report every bad line and write all the good ones (default: stop at the first
    /// bad line). The exit status is 1 either way when a line was bad.
    #[arg(long, requires = "q_file")]
    keep_going: bool,
}

impl PoseArgs {
    /// The batch options, when `--q-file` is given.
    fn batch(&self) -> Result<Option<batch::BatchOptions<'_>>, CliError> {
        let Some(path) = self.q_file.as_deref() else { return Ok(None) };
        let threads = match self.threads {
            Some(0) => {
                return Err(CliError::OutOfRange { what: "--threads", allowed: "at least 1", value: "0".to_owned() });
            }
            Some(n) => n,
            None => std::thread::available_parallelism().map_or(1, std::num::NonZeroUsize::get),
        };
        Ok(Some(batch::BatchOptions { path, threads, keep_going: self.keep_going }))
    }

    /// The single pose of `--q`, checked against the chain.
    fn single(&self, robot: &robots::Robot) -> Result<Vec<f64>, CliError> {
        let q = parse_vector("--q", self.q.as_deref().unwrap_or_default(), None)?;
        robot.chain.check_q(&q)?;
        Ok(q)
    }
}

#[derive(Args, Debug)]
struct JacobianArgs {
    #[command(flatten)]
    robot: PoseArgs,
    /// Which Jacobian.
    #[arg(long, value_enum)]
    kind: KindArg,
    /// Axes of the rows (geometric kind).
    #[arg(long, value_enum, default_value_t = FrameArg::Base)]
    frame: FrameArg,
    /// A point attached to the tool, in tool coordinates: x,y,z (geometric and analytical).
    #[arg(long, allow_hyphen_values = true)]
    point: Option<String>,
    /// Output format (default: table; with --q-file: csv, one row per pose, or jsonl).
    #[arg(long, value_enum)]
    format: Option<MatrixFormat>,
    /// Analytical kinds: refuse where |det B(α)| is at most this.
    #[arg(long, allow_hyphen_values = true, default_value_t = DEFAULT_REPRESENTATION_TOLERANCE)]
    tol: f64,
    /// Row order of the output: vw = [v; ω] (linear first, the default) or wv = [ω; v].
    #[arg(long, value_enum, default_value_t = RowOrderArg::Vw)]
    row_order: RowOrderArg,
}

#[derive(Args, Debug)]
struct AnalyzeArgs {
    #[command(flatten)]
    robot: PoseArgs,
    /// Rows of the geometric Jacobian to analyse.
    #[arg(long, value_enum, default_value_t = RowsArg::All)]
    rows: RowsArg,
    /// Rank tolerance: singular values at most this count as zero.
    #[arg(long, allow_hyphen_values = true, default_value_t = DEFAULT_RANK_TOLERANCE)]
    tol: f64,
    /// Tolerance of the geometric pattern tests (axis parallelism, distances in metres).
    #[arg(long, allow_hyphen_values = true, default_value_t = DEFAULT_GEOMETRY_TOLERANCE)]
    geometry_tol: f64,
    /// Output format (default: table; with --q-file: csv, one row per pose, or jsonl).
    #[arg(long, value_enum)]
    format: Option<AnalyzeFormat>,
}

/// Output formats of `analyze`.
#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
enum AnalyzeFormat {
    /// Aligned text for people.
    Table,
    /// One JSON object.
    Json,
    /// Batch: a header, then per pose its joint values, rank, sigma_min, manipulability,
    /// condition_number, singular and patterns.
    Csv,
    /// Batch: per pose the object of --format json, on one line (JSON Lines).
    Jsonl,
}

#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
enum KindArg {
    Spatial,
    Body,
    Geometric,
    AnalyticalZyz,
    AnalyticalRpy,
}

impl From<KindArg> for JacobianKind {
    fn from(k: KindArg) -> Self {
        match k {
            KindArg::Spatial => JacobianKind::Spatial,
            KindArg::Body => JacobianKind::Body,
            KindArg::Geometric => JacobianKind::Geometric,
            KindArg::AnalyticalZyz => JacobianKind::AnalyticalZyz,
            KindArg::AnalyticalRpy => JacobianKind::AnalyticalRpy,
        }
    }
}

#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
enum FrameArg {
    Base,
    Tool,
}

impl From<FrameArg> for ReferenceFrame {
    fn from(f: FrameArg) -> Self {
        match f {
            FrameArg::Base => ReferenceFrame::Base,
            FrameArg::Tool => ReferenceFrame::Tool,
        }
    }
}

/// Row order of printed matrices.
#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
enum RowOrderArg {
    /// `[v; ω]`, linear first (ours, the note's, Pinocchio's, Robotics Toolbox's).
    Vw,
    /// `[ω; v]`, angular first (Modern Robotics, MATLAB).
    Wv,
}

impl From<RowOrderArg> for RowOrder {
    fn from(r: RowOrderArg) -> Self {
        match r {
            RowOrderArg::Vw => RowOrder::LinearFirst,
            RowOrderArg::Wv => RowOrder::AngularFirst,
        }
    }
}

/// `--point x,y,z` (zero when absent).
fn point_arg(text: Option<&str>) -> Result<nalgebra::Vector3<f64>, CliError> {
    Ok(match text {
        Some(text) => {
            let p = parse_vector("--point", text, Some(3))?;
            nalgebra::Vector3::new(p[0], p[1], p[2])
        }
        None => nalgebra::Vector3::zeros(),
    })
}

#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
enum RowsArg {
    All,
    Linear,
    Angular,
}

impl From<RowsArg> for RowSet {
    fn from(rows: RowsArg) -> Self {
        match rows {
            RowsArg::All => RowSet::All,
            RowsArg::Linear => RowSet::Linear,
            RowsArg::Angular => RowSet::Angular,
        }
    }
}

/// Output formats of `jacobian`.
#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum MatrixFormat {
    /// Aligned, labelled text for people.
    Table,
    /// One JSON object.
    Json,
    /// Comma-separated values with a header row.
    Csv,
    /// A LaTeX `bmatrix`.
    Latex,
    /// Batch: per pose the object of `--format json`, on one line (JSON Lines).
    Jsonl,
}

/// Output formats of `robots` and `analyze`.
#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum ListFormat {
    /// Aligned text for people.
    Table,
    /// One JSON object.
    Json,
}

/// A loaded robot with its validated configuration.
struct Loaded {
    robot: robots::Robot,
    q: Vec<f64>,
}

/// What a subcommand prints: its output on stdout, and warnings (what was tolerated or
/// chosen while loading the robot) on stderr.
struct Printed {
    text: String,
    warnings: Vec<String>,
}

/// How a subcommand loads its robot: [`robots::load_kinematics`] (numbers only) or
/// [`robots::load_robot`] (with the visuals, to draw it).
type Loader = fn(&str, &robots::LoadOptions<'_>) -> Result<robots::Robot, RobotError>;

/// Loads the robot of `args` with `loader`.
fn load_source(args: &SourceArgs, loader: Loader) -> Result<robots::Robot, CliError> {
    let params = parse_params(&args.param)?;
    let options = robots::LoadOptions {
        params: &params,
        urdf: args.urdf.as_deref(),
        base: args.base.as_deref(),
        tip: args.tip.as_deref(),
    };
    Ok(loader(&args.robot, &options)?)
}

/// Loads the robot of `args` with `loader` and checks the joint values.
fn load(args: &RobotArgs, loader: Loader) -> Result<Loaded, CliError> {
    let robot = load_source(&args.source, loader)?;
    let q = parse_vector("--q", &args.q, None)?;
    robot.chain.check_q(&q)?;
    Ok(Loaded { robot, q })
}

fn run_jacobian(args: &JacobianArgs) -> Result<Printed, CliError> {
    let robot = load_source(&args.robot.source, robots::load_kinematics)?;
    let chain = &robot.chain;
    let kind = JacobianKind::from(args.kind);
    let point = point_arg(args.point.as_deref())?;
    let reference = GeometricReference { frame: args.frame.into(), point_in_tool: point };
    let row_order = RowOrder::from(args.row_order);
    if let Some(options) = args.robot.batch()? {
        return batch_jacobian(&robot, &options, args.format, kind, reference, row_order, args.tol);
    }
    let q = args.robot.single(&robot)?;
    let jacobian = chain.jacobian(kind, &q, &reference, args.tol)?;
    let base_from_tool = chain.base_from_tool(&q)?;
    let report =
        crate::report::JacobianReport { chain, q: &q, kind, reference, jacobian: &jacobian, base_from_tool, row_order };
    let text = match args.format.unwrap_or(MatrixFormat::Table) {
        MatrixFormat::Table => report.table(),
        MatrixFormat::Json => report.json(),
        MatrixFormat::Csv => report.csv(),
        MatrixFormat::Latex => report.latex(),
        MatrixFormat::Jsonl => return Err(batch_only("jsonl")),
    };
    Ok(Printed { text, warnings: robot.notes })
}

/// A format that does not go with one pose (`--q`) or with a batch (`--q-file`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
pub enum FormatMismatch {
    /// A batch format with `--q`.
    #[error(
        "--format {0} is for a batch (--q-file POSES.csv, one line per pose); for one pose (--q) use table or json"
    )]
    NeedsBatch(&'static str),
    /// A single-pose format with `--q-file`.
    #[error(
        "--format {0} prints one pose; with --q-file use csv (one row per pose) or jsonl (one JSON object per line)"
    )]
    NeedsOnePose(&'static str),
}

fn batch_only(what: &'static str) -> CliError {
    CliError::Format(FormatMismatch::NeedsBatch(what))
}

fn one_pose_only(what: &'static str) -> CliError {
    CliError::Format(FormatMismatch::NeedsOnePose(what))
}

/// Streams a batch to stdout, with warnings on stderr first.
fn stream_batch<S, MakeState, Line>(
    robot: &robots::Robot,
    options: &batch::BatchOptions<'_>,
    job: &batch::BatchJob<S, MakeState, Line>,
) -> Result<Printed, CliError>
where
    MakeState: Fn() -> S + Sync,
    Line: Fn(&mut S, &[f64], &mut String) -> Result<(), CliError> + Sync,
{
    for note in &robot.notes {
        eprintln!("warning: {note}");
    }
    let stdout = std::io::stdout();
    let mut out = std::io::BufWriter::with_capacity(1 << 20, stdout.lock());
    let result = batch::run(&robot.chain, options, job, &mut out, &mut |w| eprintln!("{w}"));
    match result {
        Ok(_) => Ok(Printed { text: String::new(), warnings: Vec::new() }),
        // A closed pipe (`| head`) ends the batch quietly.
        Err(CliError::Output(e)) if e.kind() == std::io::ErrorKind::BrokenPipe => {
            Ok(Printed { text: String::new(), warnings: Vec::new() })
        }
        Err(e) => Err(e),
    }
}

/// The pose's values, comma separated, in shortest round-trip form.
fn push_pose(out: &mut String, q: &[f64]) {
    use std::fmt::Write as _;
    for (i, v) in q.iter().enumerate() {
        let v = if *v == 0.0 { 0.0 } else { *v };
        let _ = if i == 0 { write!(out, "{v:?}") } else { write!(out, ",{v:?}") };
    }
}

fn pose_header(chain: &crate::kinematics::Chain) -> String {
    chain.dof_names().iter().map(|n| batch::csv_field(n)).collect::<Vec<_>>().join(",")
}

fn batch_jacobian(
    robot: &robots::Robot,
    options: &batch::BatchOptions<'_>,
    format: Option<MatrixFormat>,
    kind: JacobianKind,
    reference: GeometricReference,
    row_order: RowOrder,
    tol: f64,
) -> Result<Printed, CliError> {
    let chain = &robot.chain;
    let labels = row_order.labels(kind);
    match format.unwrap_or(MatrixFormat::Csv) {
        MatrixFormat::Csv => {
            let mut header = pose_header(chain);
            for label in &labels {
                for name in chain.dof_names() {
                    header.push(',');
                    header.push_str(&batch::csv_field(&format!("{label}:{name}")));
                }
            }
            let job = batch::BatchJob {
                header: Some(header),
                state: || (),
                line: |_: &mut (), q: &[f64], out: &mut String| {
                    let j = row_order.apply(&chain.jacobian(kind, q, &reference, tol)?);
                    push_pose(out, q);
                    batch::push_values(out, (0..6).flat_map(|r| (0..j.ncols()).map(move |c| (r, c))).map(|rc| j[rc]));
                    out.push('\n');
                    Ok(())
                },
            };
            stream_batch(robot, options, &job)
        }
        MatrixFormat::Jsonl => {
            let job = batch::BatchJob {
                header: None,
                state: || (),
                line: |_: &mut (), q: &[f64], out: &mut String| {
                    let jacobian = chain.jacobian(kind, q, &reference, tol)?;
                    let base_from_tool = chain.base_from_tool(q)?;
                    let report = crate::report::JacobianReport {
                        chain,
                        q,
                        kind,
                        reference,
                        jacobian: &jacobian,
                        base_from_tool,
                        row_order,
                    };
                    out.push_str(&report.json_value().to_string());
                    out.push('\n');
                    Ok(())
                },
            };
            stream_batch(robot, options, &job)
        }
        MatrixFormat::Table => Err(one_pose_only("table")),
        MatrixFormat::Json => Err(one_pose_only("json")),
        MatrixFormat::Latex => Err(one_pose_only("latex")),
    }
}

fn run_analyze(args: &AnalyzeArgs) -> Result<Printed, CliError> {
    let robot = load_source(&args.robot.source, robots::load_kinematics)?;
    let chain = &robot.chain;
    let rows = RowSet::from(args.rows);
    let options = AnalysisOptions { rows, rank_tolerance: args.tol, geometry_tolerance: args.geometry_tol };
    if let Some(batch_options) = args.robot.batch()? {
        return batch_analyze(&robot, &batch_options, args.format, &options);
    }
    let q = args.robot.single(&robot)?;
    let analysis = chain.analyze(&q, &options)?;
    let report = crate::report::AnalysisReport { chain, q: &q, analysis: &analysis };
    let text = match args.format.unwrap_or(AnalyzeFormat::Table) {
        AnalyzeFormat::Table => report.table(),
        AnalyzeFormat::Json => report.json(),
        AnalyzeFormat::Csv => return Err(batch_only("csv")),
        AnalyzeFormat::Jsonl => return Err(batch_only("jsonl")),
    };
    Ok(Printed { text, warnings: robot.notes })
}

/// The `patterns` cell: `kind(joint joint …)` for each pattern, `;`-separated.
fn patterns_cell(chain: &crate::kinematics::Chain, analysis: &crate::kinematics::SingularityAnalysis) -> String {
    let cell = analysis
        .patterns
        .iter()
        .map(|p| {
            let joints: Vec<&str> = p.joints.iter().map(|&j| chain.joints()[j].name.as_str()).collect();
            format!("{}({})", p.kind.name(), joints.join(" "))
        })
        .collect::<Vec<_>>()
        .join(";");
    batch::csv_field(&cell)
}

fn batch_analyze(
    robot: &robots::Robot,
    batch_options: &batch::BatchOptions<'_>,
    format: Option<AnalyzeFormat>,
    options: &AnalysisOptions,
) -> Result<Printed, CliError> {
    use crate::kinematics::SingularityAnalysis;
    let chain = &robot.chain;
    match format.unwrap_or(AnalyzeFormat::Csv) {
        AnalyzeFormat::Csv => {
            let header =
                format!("{},rank,sigma_min,manipulability,condition_number,singular,patterns", pose_header(chain));
            let job = batch::BatchJob {
                header: Some(header),
                state: SingularityAnalysis::empty,
                line: |a: &mut SingularityAnalysis, q: &[f64], out: &mut String| {
                    use std::fmt::Write as _;
                    chain.analyze_into(q, options, a)?;
                    push_pose(out, q);
                    let _ = write!(out, ",{}", a.rank);
                    let sigma_min = a.singular_values.last().copied().unwrap_or(0.0);
                    batch::push_values(out, [sigma_min, a.manipulability, a.condition_number]);
                    let _ = writeln!(out, ",{},{}", a.singular, patterns_cell(chain, a));
                    Ok(())
                },
            };
            stream_batch(robot, batch_options, &job)
        }
        AnalyzeFormat::Jsonl => {
            let job = batch::BatchJob {
                header: None,
                state: SingularityAnalysis::empty,
                line: |a: &mut SingularityAnalysis, q: &[f64], out: &mut String| {
                    chain.analyze_into(q, options, a)?;
                    let report = crate::report::AnalysisReport { chain, q, analysis: a };
                    out.push_str(&report.json_value().to_string());
                    out.push('\n');
                    Ok(())
                },
            };
            stream_batch(robot, batch_options, &job)
        }
        AnalyzeFormat::Table => Err(one_pose_only("table")),
        AnalyzeFormat::Json => Err(one_pose_only("json")),
    }
}

fn run_gui() -> Result<Printed, CliError> {
    #[cfg(not(target_arch = "wasm32"))]
    crate::app::run_native().map_err(|e| CliError::Gui { reason: e.to_string() })?;
    #[cfg(target_arch = "wasm32")]
    return Err(CliError::Gui { reason: "the web build runs from web/index.html".to_owned() });
    #[cfg(not(target_arch = "wasm32"))]
    Ok(Printed { text: String::new(), warnings: Vec::new() })
}

fn run(cli: &Cli) -> Result<Printed, CliError> {
    let Some(command) = &cli.command else {
        return run_gui();
    };
    match command {
        Command::Gui => run_gui(),
        Command::Robots { format } => Ok(Printed {
            text: match format {
                ListFormat::Table => crate::report::robots_table(),
                ListFormat::Json => crate::report::robots_json(),
            },
            warnings: Vec::new(),
        }),
        Command::Jacobian(args) => run_jacobian(args),
        Command::Analyze(args) => run_analyze(args),
        Command::Snap(args) => explore::run_snap(args),
        Command::Nullspace(args) => explore::run_nullspace(args),
        Command::Map(args) => map::run_map(args),
        Command::Workspace(args) => map::run_workspace(args),
        Command::Render(args) => render::run_render(args),
        Command::Lesson(args) => lesson::run_lesson(args),
    }
}

/// Runs the command line with the process arguments; the binary's whole `main`.
pub fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            // Help and version go to stdout with status 0; usage errors to stderr with 2.
            let _ = e.print();
            return if e.use_stderr() { ExitCode::from(2) } else { ExitCode::SUCCESS };
        }
    };
    match run(&cli) {
        Ok(Printed { text, warnings }) => {
            for warning in warnings {
                eprintln!("warning: {warning}");
            }
            let mut out = std::io::stdout().lock();
            match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
                Ok(()) => ExitCode::SUCCESS,
                Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => ExitCode::SUCCESS,
                Err(e) => {
                    eprintln!("error: {}", CliError::Output(e));
                    ExitCode::FAILURE
                }
            }
        }
        Err(e) => {
            // One line, even when a parser's message spans several.
            let message = e.to_string().split_whitespace().collect::<Vec<_>>().join(" ");
            eprintln!("error: {message}");
            ExitCode::FAILURE
        }
    }
}
