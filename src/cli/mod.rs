//! The `jaclab` command line: `robots`, `jacobian`, `analyze`.
//!
//! Every subcommand builds its whole output before printing, so bad input prints one line on
//! stderr, nothing on stdout, and exits with status 1.

mod format;
mod parse;

use std::io::Write;
use std::process::ExitCode;

use clap::{Args, Parser, Subcommand, ValueEnum};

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
    /// Writing the output failed.
    #[error("cannot write output: {0}")]
    Output(#[from] std::io::Error),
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
    #[command(subcommand)]
    command: Command,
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
}

#[derive(Args, Debug)]
struct RobotArgs {
    /// A built-in robot (see `jaclab robots`) or a path to a .urdf file.
    #[arg(long)]
    robot: String,
    /// Built-in parameter overrides, name=value[,name=value...] (repeatable).
    #[arg(long, allow_hyphen_values = true)]
    param: Vec<String>,
    /// URDF: the base link of the chain (default: the root link).
    #[arg(long)]
    base: Option<String>,
    /// URDF: the tip link (default: the end of the longest movable chain).
    #[arg(long)]
    tip: Option<String>,
    /// Joint values, comma separated (radians / metres; pi/2, 30deg also accepted).
    #[arg(long, allow_hyphen_values = true)]
    q: String,
}

#[derive(Args, Debug)]
struct JacobianArgs {
    #[command(flatten)]
    robot: RobotArgs,
    /// Which Jacobian.
    #[arg(long, value_enum)]
    kind: KindArg,
    /// Axes of the rows (geometric kind).
    #[arg(long, value_enum, default_value_t = FrameArg::Base)]
    frame: FrameArg,
    /// A point attached to the tool, in tool coordinates: x,y,z (geometric and analytical).
    #[arg(long, allow_hyphen_values = true)]
    point: Option<String>,
    /// Output format.
    #[arg(long, value_enum, default_value_t = MatrixFormat::Table)]
    format: MatrixFormat,
    /// Analytical kinds: refuse where |det B(α)| is at most this.
    #[arg(long, allow_hyphen_values = true, default_value_t = DEFAULT_REPRESENTATION_TOLERANCE)]
    tol: f64,
}

#[derive(Args, Debug)]
struct AnalyzeArgs {
    #[command(flatten)]
    robot: RobotArgs,
    /// Rows of the geometric Jacobian to analyse.
    #[arg(long, value_enum, default_value_t = RowsArg::All)]
    rows: RowsArg,
    /// Rank tolerance: singular values at most this count as zero.
    #[arg(long, allow_hyphen_values = true, default_value_t = DEFAULT_RANK_TOLERANCE)]
    tol: f64,
    /// Tolerance of the geometric pattern tests (axis parallelism, distances in metres).
    #[arg(long, allow_hyphen_values = true, default_value_t = DEFAULT_GEOMETRY_TOLERANCE)]
    geometry_tol: f64,
    /// Output format.
    #[arg(long, value_enum, default_value_t = ListFormat::Table)]
    format: ListFormat,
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

#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
enum RowsArg {
    All,
    Linear,
    Angular,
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
    chain: crate::kinematics::Chain,
    q: Vec<f64>,
}

fn load(args: &RobotArgs) -> Result<Loaded, CliError> {
    let params = parse_params(&args.param)?;
    let chain = robots::load(&args.robot, &params, args.base.as_deref(), args.tip.as_deref())?;
    let q = parse_vector("--q", &args.q, None)?;
    chain.check_q(&q)?;
    Ok(Loaded { chain, q })
}

fn run_jacobian(args: &JacobianArgs) -> Result<String, CliError> {
    let Loaded { chain, q } = load(&args.robot)?;
    let kind = JacobianKind::from(args.kind);
    let point = match &args.point {
        Some(text) => {
            let p = parse_vector("--point", text, Some(3))?;
            nalgebra::Vector3::new(p[0], p[1], p[2])
        }
        None => nalgebra::Vector3::zeros(),
    };
    let frame = match args.frame {
        FrameArg::Base => ReferenceFrame::Base,
        FrameArg::Tool => ReferenceFrame::Tool,
    };
    let reference = GeometricReference { frame, point_in_tool: point };
    let jacobian = chain.jacobian(kind, &q, &reference, args.tol)?;
    let base_from_tool = chain.base_from_tool(&q)?;
    let report = format::JacobianReport { chain: &chain, q: &q, kind, reference, jacobian: &jacobian, base_from_tool };
    Ok(match args.format {
        MatrixFormat::Table => report.table(),
        MatrixFormat::Json => report.json(),
        MatrixFormat::Csv => report.csv(),
        MatrixFormat::Latex => report.latex(),
    })
}

fn run_analyze(args: &AnalyzeArgs) -> Result<String, CliError> {
    let Loaded { chain, q } = load(&args.robot)?;
    let rows = match args.rows {
        RowsArg::All => RowSet::All,
        RowsArg::Linear => RowSet::Linear,
        RowsArg::Angular => RowSet::Angular,
    };
    let options = AnalysisOptions { rows, rank_tolerance: args.tol, geometry_tolerance: args.geometry_tol };
    let analysis = chain.analyze(&q, &options)?;
    let report = format::AnalysisReport { chain: &chain, q: &q, analysis: &analysis };
    Ok(match args.format {
        ListFormat::Table => report.table(),
        ListFormat::Json => report.json(),
    })
}

fn run(cli: &Cli) -> Result<String, CliError> {
    match &cli.command {
        Command::Robots { format } => Ok(match format {
            ListFormat::Table => format::robots_table(),
            ListFormat::Json => format::robots_json(),
        }),
        Command::Jacobian(args) => run_jacobian(args),
        Command::Analyze(args) => run_analyze(args),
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
        Ok(text) => {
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
