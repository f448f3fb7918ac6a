//! The `jaclab` command line: `robots`, `jacobian`, `analyze`, `snap`, `nullspace`, `map`,
//! `workspace`, `render`, `lesson`, `gui`.
//!
//! Every subcommand builds its whole output before printing, so bad input prints one line on
//! stderr, nothing on stdout, and exits with status 1. The batch mode of `analyze` and
//! `jacobian` (`--q-file`) streams instead: one line per pose, as it goes (`cli/batch.rs`).

mod batch;
mod explore;
mod lesson;
mod map;
mod parse;
mod poses;
mod render;

use std::io::Write;
use std::process::ExitCode;

use clap::{Args, Parser, Subcommand, ValueEnum};

use crate::kinematics::conventions::RowOrder;
use crate::kinematics::{JacobianKind, KinematicsError, ReferenceFrame, RowSet};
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
    /// A lesson step's robot by link has no files here.
    #[error("step {step}'s robot '{urdf}': {reason}")]
    LessonRobot {
        /// The step, from 1.
        step: usize,
        /// The URDF as the lesson gives it.
        urdf: String,
        /// Where it was looked for.
        reason: String,
    },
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
    Format(#[from] poses::FormatMismatch),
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
    Jacobian(poses::JacobianArgs),
    /// Singularity analysis of the geometric Jacobian at a configuration.
    Analyze(poses::AnalyzeArgs),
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
        lenient_tip: false,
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
        Command::Jacobian(args) => poses::run_jacobian(args),
        Command::Analyze(args) => poses::run_analyze(args),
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
