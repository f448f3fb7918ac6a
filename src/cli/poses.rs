//! `jaclab jacobian` and `jaclab analyze`: one pose (`--q`), printed as a table, JSON, CSV or
//! LaTeX, or a batch (`--q-file`), one CSV row or JSON line per pose, streamed by [`super::batch`].

use clap::{Args, ValueEnum};

use super::{
    CliError, FrameArg, KindArg, MatrixFormat, Printed, RowOrderArg, RowsArg, SourceArgs, batch, load_source,
    parse_vector, point_arg,
};
use crate::kinematics::conventions::RowOrder;
use crate::kinematics::jacobian::GeometricReference;
use crate::kinematics::{
    AnalysisOptions, DEFAULT_GEOMETRY_TOLERANCE, DEFAULT_RANK_TOLERANCE, DEFAULT_REPRESENTATION_TOLERANCE,
    JacobianKind, RowSet,
};
use crate::robots;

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
pub(super) struct JacobianArgs {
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
pub(super) struct AnalyzeArgs {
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

pub(super) fn run_jacobian(args: &JacobianArgs) -> Result<Printed, CliError> {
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

pub(super) fn run_analyze(args: &AnalyzeArgs) -> Result<Printed, CliError> {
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
