//! Batch mode of `analyze` and `jacobian`: `--q-file POSES.csv` (or `-` for stdin) gives one
//! output line per pose, streamed: the file is read in blocks of [`BLOCK_LINES`] lines, each
//! block shared out over `--threads` workers and written in order, so memory stays the same
//! for any length of file.
//!
//! Input: comma-separated joint values, one pose per line (numbers as `--q` takes them: `0.5`,
//! `pi/2`, `30deg`); blank lines are skipped. The first line may be a header of joint names, in
//! any order; columns that name no joint (a time stamp) are left out, with a warning. A bad
//! line is reported with its number and field; the run stops there (what came before it is
//! written), or with `--keep-going` reports every bad line and writes all the good ones.

use std::fmt::Write as _;
use std::io::{BufRead, Write};

use super::CliError;
use crate::kinematics::Chain;

/// Lines per block: each worker gets a contiguous share of a block.
pub const BLOCK_LINES: usize = 16_384;

/// How `--q-file` is read and the results written.
pub struct BatchOptions<'a> {
    /// The file, or `-` for standard input.
    pub path: &'a str,
    /// Worker threads (at least 1).
    pub threads: usize,
    /// Report bad lines and go on.
    pub keep_going: bool,
}

/// What each pose turns into: a header line, then one line per pose written by `line` with a
/// per-worker state made by `state`.
pub struct BatchJob<S, MakeState, Line>
where
    MakeState: Fn() -> S + Sync,
    Line: Fn(&mut S, &[f64], &mut String) -> Result<(), CliError> + Sync,
{
    /// The header line (without its newline), if the format has one.
    pub header: Option<String>,
    /// A worker's reusable state (an analysis result, a matrix).
    pub state: MakeState,
    /// Appends the output line of one pose, newline included.
    pub line: Line,
}

/// The joint value columns of the input: which field holds each degree of freedom.
struct Columns {
    /// `field_of[d]` is the field index of degree of freedom `d`.
    field_of: Vec<usize>,
    /// Fields per line.
    fields: usize,
    /// The joint names, in the chain's order (for messages).
    names: Vec<String>,
}

/// A line that could not be used.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("line {line}: {reason}")]
pub struct BadLine {
    /// One-based line number in the input.
    pub line: usize,
    /// What is wrong, naming the field.
    pub reason: String,
}

fn split_fields(line: &str) -> impl Iterator<Item = &str> {
    line.split(',').map(str::trim)
}

/// A joint value: plain decimals the fast way, then everything `--q` accepts.
fn parse_value(text: &str) -> Option<f64> {
    match text.parse::<f64>() {
        Ok(v) => Some(v),
        Err(_) => crate::units::parse_number("q", text).ok(),
    }
}

impl Columns {
    /// From the first line: a header of joint names (some field is not a number), or the
    /// chain's order. Returns the columns, whether the line was a header, and warnings.
    fn from_first_line(chain: &Chain, first: &str, line: usize) -> Result<(Self, bool, Vec<String>), BadLine> {
        let names = chain.dof_names();
        let fields: Vec<&str> = split_fields(first).collect();
        if fields.iter().all(|f| parse_value(f).is_some()) {
            let columns = Columns { field_of: (0..names.len()).collect(), fields: names.len(), names };
            return Ok((columns, false, Vec::new()));
        }
        let mut field_of = Vec::with_capacity(names.len());
        for name in &names {
            let found: Vec<usize> = (0..fields.len()).filter(|&i| fields[i] == name).collect();
            match found.as_slice() {
                [i] => field_of.push(*i),
                [] => {
                    return Err(BadLine {
                        line,
                        reason: format!(
                            "the header has no column '{name}' (joints: {}; header: {})",
                            names.join(", "),
                            fields.join(", ")
                        ),
                    });
                }
                _ => return Err(BadLine { line, reason: format!("the header names joint '{name}' twice") }),
            }
        }
        let ignored: Vec<&str> = fields.iter().copied().filter(|f| !names.iter().any(|n| n == f)).collect();
        let warnings = if ignored.is_empty() {
            Vec::new()
        } else {
            vec![format!("warning: --q-file: ignoring the columns that name no joint: {}", ignored.join(", "))]
        };
        Ok((Columns { field_of, fields: fields.len(), names }, true, warnings))
    }

    /// The pose of one line, into `q`.
    fn parse(&self, text: &str, line: usize, q: &mut Vec<f64>) -> Result<(), BadLine> {
        q.clear();
        q.resize(self.field_of.len(), 0.0);
        let mut count = 0;
        for (i, field) in split_fields(text).enumerate() {
            count += 1;
            if i >= self.fields {
                continue;
            }
            if let Some(d) = self.field_of.iter().position(|&f| f == i) {
                let Some(value) = parse_value(field).filter(|v| v.is_finite()) else {
                    return Err(BadLine {
                        line,
                        reason: format!(
                            "field {} ({}): cannot read '{field}' as a finite number (use decimals such as -0.5, or pi/2, 90deg)",
                            i + 1,
                            self.names[d]
                        ),
                    });
                };
                q[d] = value;
            }
        }
        if count != self.fields {
            return Err(BadLine {
                line,
                reason: format!(
                    "expected {} comma-separated values ({}), got {count}",
                    self.fields,
                    if self.fields == self.names.len() { self.names.join(", ") } else { "as in the header".to_owned() }
                ),
            });
        }
        Ok(())
    }
}

/// The result of one worker's share of a block.
struct Share {
    text: String,
    /// Poses written into `text`.
    lines: usize,
    /// Bad lines, in order (with `keep_going` all of them, else at most the first).
    bad: Vec<BadLine>,
}

/// Runs `job` over every pose of `options.path`, writing to `out`; warnings go to `warn` first.
/// Returns the number of poses written, or the first bad line (default) or a count of them
/// (`keep_going`, each also passed to `warn`).
pub fn run<S, MakeState, Line>(
    chain: &Chain,
    options: &BatchOptions<'_>,
    job: &BatchJob<S, MakeState, Line>,
    out: &mut dyn Write,
    warn: &mut dyn FnMut(&str),
) -> Result<usize, CliError>
where
    MakeState: Fn() -> S + Sync,
    Line: Fn(&mut S, &[f64], &mut String) -> Result<(), CliError> + Sync,
{
    let mut input: Box<dyn BufRead> = if options.path == "-" {
        Box::new(std::io::stdin().lock())
    } else {
        let file = std::fs::File::open(options.path)
            .map_err(|source| CliError::ReadFile { path: options.path.into(), source })?;
        Box::new(std::io::BufReader::with_capacity(1 << 20, file))
    };
    let threads = options.threads.max(1);
    let mut columns: Option<Columns> = None;
    let mut line_number = 0usize;
    let mut written = 0usize;
    let mut bad_count = 0usize;
    let mut block: Vec<(usize, String)> = Vec::with_capacity(BLOCK_LINES);
    let mut spare: Vec<String> = Vec::new();
    let mut header_written = false;
    loop {
        // Fill a block with numbered, non-blank lines.
        let mut ended = false;
        while block.len() < BLOCK_LINES {
            let mut bytes = spare.pop().unwrap_or_default().into_bytes();
            bytes.clear();
            let read = input
                .read_until(b'\n', &mut bytes)
                .map_err(|source| CliError::ReadFile { path: options.path.into(), source })?;
            if read == 0 {
                ended = true;
                break;
            }
            line_number += 1;
            let text = match String::from_utf8(bytes) {
                Ok(t) => t,
                Err(_) => {
                    let bad = BadLine { line: line_number, reason: "not UTF-8 text".to_owned() };
                    if !options.keep_going {
                        return Err(CliError::Batch(bad));
                    }
                    warn(&format!("error: {bad}"));
                    bad_count += 1;
                    continue;
                }
            };
            if text.trim().is_empty() {
                spare.push(text);
                continue;
            }
            if columns.is_none() {
                let (found, header, warnings) =
                    Columns::from_first_line(chain, text.trim_end(), line_number).map_err(CliError::Batch)?;
                for w in &warnings {
                    warn(w);
                }
                columns = Some(found);
                if header {
                    continue;
                }
            }
            block.push((line_number, text));
        }
        if !header_written {
            if let Some(header) = &job.header {
                writeln!(out, "{header}")?;
            }
            header_written = true;
        }
        let Some(cols) = &columns else { break };
        let shares = process_block(&block, cols, job, threads, options.keep_going);
        for share in shares {
            out.write_all(share.text.as_bytes())?;
            written += share.lines;
            for bad in share.bad {
                if !options.keep_going {
                    out.flush()?;
                    return Err(CliError::Batch(bad));
                }
                warn(&format!("error: {bad}"));
                bad_count += 1;
            }
        }
        spare.extend(block.drain(..).map(|(_, t)| t));
        if ended {
            break;
        }
    }
    out.flush()?;
    if bad_count > 0 {
        return Err(CliError::BadLines { bad: bad_count, written });
    }
    Ok(written)
}

/// Shares a block out over `threads` workers (contiguous ranges) and returns their outputs in
/// order. Without `keep_going` a worker stops at its first bad line.
fn process_block<S, MakeState, Line>(
    block: &[(usize, String)],
    columns: &Columns,
    job: &BatchJob<S, MakeState, Line>,
    threads: usize,
    keep_going: bool,
) -> Vec<Share>
where
    MakeState: Fn() -> S + Sync,
    Line: Fn(&mut S, &[f64], &mut String) -> Result<(), CliError> + Sync,
{
    let work = |lines: &[(usize, String)]| {
        let mut state = (job.state)();
        let mut share = Share { text: String::with_capacity(lines.len() * 128), lines: 0, bad: Vec::new() };
        let mut q = Vec::new();
        for (number, text) in lines {
            let before = share.text.len();
            let result = columns.parse(text.trim_end(), *number, &mut q).and_then(|()| {
                (job.line)(&mut state, &q, &mut share.text)
                    .map_err(|e| BadLine { line: *number, reason: one_line(&e.to_string()) })
            });
            match result {
                Ok(()) => share.lines += 1,
                Err(bad) => {
                    share.text.truncate(before);
                    share.bad.push(bad);
                    if !keep_going {
                        break;
                    }
                }
            }
        }
        share
    };
    if threads <= 1 || block.len() < 2 * threads {
        return vec![work(block)];
    }
    let per = block.len().div_ceil(threads);
    std::thread::scope(|scope| {
        let handles: Vec<_> = block.chunks(per).map(|lines| scope.spawn(move || work(lines))).collect();
        handles.into_iter().map(|h| h.join().unwrap_or_else(|panic| std::panic::resume_unwind(panic))).collect()
    })
}

fn one_line(text: &str) -> String {
    text.split_whitespace().collect::<Vec<_>>().join(" ")
}

/// A CSV field, quoted when it holds a comma, quote or line break.
pub fn csv_field(text: &str) -> String {
    if text.contains([',', '"', '\n', '\r']) { format!("\"{}\"", text.replace('"', "\"\"")) } else { text.to_owned() }
}

/// Appends `,x` for every value in shortest round-trip form (`inf` for infinity).
pub fn push_values(out: &mut String, values: impl IntoIterator<Item = f64>) {
    for v in values {
        let v = if v == 0.0 { 0.0 } else { v };
        let _ = write!(out, ",{v:?}");
    }
}
