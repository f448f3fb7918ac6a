//! `jaclab lesson NAME --out DIR`: every step of a lesson rendered to `DIR/step-NN.png`, with
//! `DIR/index.html` holding the step texts, the construction formulas and the numbers: a
//! handout that works offline.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use clap::Args;

use super::{CliError, Printed};
use crate::kinematics::DEFAULT_REPRESENTATION_TOLERANCE;
use crate::lesson::markdown::{escape_html, to_html};
use crate::lesson::{Lesson, RobotLink, StepRobot, StepState};
use crate::render::scene::SceneOptions;
use crate::render::{HeadlessRenderer, ImageRequest};
use crate::robots::{LoadOptions, Robot};

#[derive(Args, Debug)]
pub(super) struct LessonArgs {
    /// A built-in lesson (`note`) or a lesson .json file.
    name: String,
    /// The folder to write step-NN.png and index.html into (created if missing).
    #[arg(long)]
    out: PathBuf,
    /// Image width in pixels.
    #[arg(long, default_value_t = 960)]
    width: u32,
    /// Image height in pixels.
    #[arg(long, default_value_t = 640)]
    height: u32,
    /// Where the files of robots by link are: a URL's path is looked up inside this folder
    /// (`https://course.example.edu/robots/arm.urdf` → `DIR/robots/arm.urdf`, else
    /// `DIR/arm.urdf`); relative ones are looked up next to the lesson file first.
    #[arg(long, value_name = "DIR")]
    robots: Option<PathBuf>,
}

/// Where a robot by link's URDF is on this machine: candidates in order, and the first that exists.
fn find_link_urdf(link: &RobotLink, lesson_file: Option<&Path>, robots: Option<&Path>) -> Result<PathBuf, String> {
    let lower = link.urdf.to_ascii_lowercase();
    let mut tried: Vec<PathBuf> = Vec::new();
    let url_path = if lower.starts_with("http://") || lower.starts_with("https://") {
        // The path after the host, without query or fragment.
        let rest = link.urdf.split_once("://").map_or("", |(_, r)| r);
        rest.split_once('/').map_or("", |(_, p)| p).split(['?', '#']).next().unwrap_or_default().to_owned()
    } else {
        if let Some(folder) = lesson_file.and_then(Path::parent) {
            tried.push(folder.join(&link.urdf));
        } else {
            tried.push(PathBuf::from(&link.urdf));
        }
        link.urdf.trim_start_matches("./").to_owned()
    };
    if let Some(dir) = robots {
        // The whole path, then with leading folders dropped one by one.
        let parts: Vec<&str> = url_path.split('/').filter(|p| !p.is_empty() && *p != ".." && *p != ".").collect();
        for k in 0..parts.len() {
            tried.push(dir.join(parts[k..].join("/")));
        }
    }
    tried.iter().find(|p| p.is_file()).cloned().ok_or_else(|| {
        let looked: Vec<String> = tried.iter().map(|p| p.display().to_string()).collect();
        if looked.is_empty() {
            "give --robots DIR, a folder holding the course's robot files".to_owned()
        } else if robots.is_none() {
            format!("no file at {}; give --robots DIR, a folder holding the course's robot files", looked.join(", "))
        } else {
            format!("no file at {}", looked.join(", "))
        }
    })
}

/// Step `number` settled on its robot: a built-in or defined robot as the lesson says, a robot
/// by link read from its files here.
fn step_on_its_robot(
    lesson: &Lesson,
    number: usize,
    lesson_file: Option<&Path>,
    robots: Option<&Path>,
) -> Result<(StepState, Robot), CliError> {
    let state = lesson.resolve(number)?;
    let StepRobot::Link(link) = &state.robot else {
        let robot = Robot::new(state.chain()?);
        return Ok((state, robot));
    };
    let path = find_link_urdf(link, lesson_file, robots).map_err(|reason| CliError::LessonRobot {
        step: number,
        urdf: link.urdf.clone(),
        reason,
    })?;
    // The tip as the app picks it (an ambiguous default chosen by name).
    let options =
        LoadOptions { base: link.base.as_deref(), tip: link.tip.as_deref(), lenient_tip: true, ..Default::default() };
    let robot = crate::robots::load_robot(&path.to_string_lossy(), &options)?;
    let state = lesson.resolve_on(number, &robot.chain)?;
    Ok((state, robot))
}

fn read_lesson(name: &str) -> Result<Lesson, CliError> {
    let path = std::path::Path::new(name);
    if name.ends_with(".json") || path.is_file() {
        let text = std::fs::read_to_string(path).map_err(|e| crate::lesson::LessonError::Json {
            name: name.to_owned(),
            reason: format!("cannot read the file: {e}"),
        })?;
        return Ok(Lesson::parse(name, &text)?);
    }
    Ok(Lesson::builtin(name)?)
}

/// The step's matrix as an HTML table (rows `[v; ω]`), or why it does not exist.
fn matrix_html(state: &StepState, chain: &crate::kinematics::Chain) -> String {
    let j = match chain.jacobian(state.kind, &state.q, &state.reference(), DEFAULT_REPRESENTATION_TOLERANCE) {
        Ok(j) => j,
        Err(e) => return format!("<p class=\"why\">{}</p>\n", escape_html(&e.to_string())),
    };
    let mut out = format!(
        "<table class=\"matrix\"><caption>{} Jacobian, rows {}</caption>\n<tr><th></th>",
        state.kind.name(),
        if state.kind.euler_convention().is_some() { "[ḋ; α̇]" } else { "[v; ω]" }
    );
    for name in chain.dof_names() {
        let _ = write!(out, "<th>{}</th>", escape_html(&name));
    }
    out.push_str("</tr>\n");
    for (r, label) in state.kind.row_labels().iter().enumerate() {
        let _ = write!(out, "<tr><th>{label}</th>");
        for c in 0..j.ncols() {
            let _ = write!(out, "<td>{}</td>", crate::kinematics::construction::number(j[(r, c)]));
        }
        out.push_str("</tr>\n");
    }
    out.push_str("</table>\n");
    out
}

fn step_html(
    state: &StepState,
    chain: &crate::kinematics::Chain,
    lesson: &Lesson,
    image: &str,
) -> Result<String, CliError> {
    let step = &lesson.steps[state.number - 1];
    let mut out = String::new();
    let _ = writeln!(out, "<section id=\"step-{}\">", state.number);
    let _ = writeln!(out, "<h2>{}. {}</h2>", state.number, escape_html(&step.title));
    let _ = writeln!(out, "<img src=\"{image}\" alt=\"step {}: {}\">", state.number, escape_html(&step.title));
    out.push_str(&to_html(&step.text));
    let _ = writeln!(
        out,
        "<p class=\"state\">{} · {} · q = ({})</p>",
        escape_html(&state.robot.label()),
        state.kind.name(),
        state.q.iter().map(|x| crate::kinematics::construction::number(*x)).collect::<Vec<_>>().join(", ")
    );
    if let Some(build) = state.build_step {
        let construction =
            chain.construction(state.kind, &state.q, &state.reference(), DEFAULT_REPRESENTATION_TOLERANCE)?;
        if let Some(s) = construction.steps.get(build - 1) {
            let _ = writeln!(out, "<p><strong>Construction step {build} of {}</strong></p>", construction.len());
            let _ = writeln!(out, "<pre class=\"formula\">{}</pre>", escape_html(&s.formula));
            let _ = writeln!(out, "<p>{}</p>", escape_html(&s.explanation));
        }
    }
    out.push_str(&matrix_html(state, chain));
    if let Some(question) = &step.question {
        let live = state.live(chain);
        let precision = question.precision_text();
        let _ = writeln!(
            out,
            "<div class=\"question\"><p><strong>Question.</strong> {}{}</p>",
            escape_html(&question.prompt),
            if precision.is_empty() { String::new() } else { format!(" <em>({})</em>", escape_html(&precision)) }
        );
        if !question.choices.is_empty() {
            out.push_str("<ol>");
            for choice in &question.choices {
                let _ = write!(out, "<li>{}</li>", escape_html(choice));
            }
            out.push_str("</ol>\n");
        }
        let answer = question.expected(&live).map(|a| question.answer_text(&a)).unwrap_or_else(|e| e);
        let _ = writeln!(
            out,
            "<details><summary>Answer</summary><p>{}{}</p></details></div>",
            escape_html(&answer),
            if question.explanation.is_empty() {
                String::new()
            } else {
                format!(". {}", escape_html(&question.explanation))
            }
        );
    }
    out.push_str("</section>\n");
    Ok(out)
}

const STYLE: &str = "body{font-family:system-ui,sans-serif;max-width:60rem;margin:2rem auto;padding:0 1rem;line-height:1.5;color:#1d2330}\
img{max-width:100%;border:1px solid #d0d4da;border-radius:6px}\
table.matrix{border-collapse:collapse;font-family:ui-monospace,monospace;margin:1rem 0}\
table.matrix td,table.matrix th{padding:.15rem .5rem;text-align:right;border-bottom:1px solid #eceff3}\
pre.formula{background:#f5f6f8;padding:.75rem;border-radius:6px;white-space:pre-wrap}\
.question{background:#fff7e6;padding:.5rem 1rem;border-radius:6px}.state{color:#5a6170;font-size:.9em}\
section{margin-bottom:3rem}";

pub(super) fn run_lesson(args: &LessonArgs) -> Result<Printed, CliError> {
    let lesson = read_lesson(&args.name)?;
    let lesson_file = Path::new(&args.name);
    let lesson_file = lesson_file.is_file().then_some(lesson_file);
    std::fs::create_dir_all(&args.out).map_err(|source| CliError::WriteFile { path: args.out.clone(), source })?;
    let mut renderer = HeadlessRenderer::new()?;
    let mut sections = String::new();
    let mut toc = String::from("<ol>\n");
    for number in 1..=lesson.len() {
        let (state, robot) = step_on_its_robot(&lesson, number, lesson_file, args.robots.as_deref())?;
        let options = SceneOptions {
            show: state.show,
            qdot: Some(state.qdot.clone()),
            highlight_column: state.highlight_column,
            construction: state.build_step.map(|b| (state.kind, state.reference(), b)),
            point_in_tool: nalgebra::Vector3::from(state.point),
            ..Default::default()
        };
        let mut request = ImageRequest { width: args.width, height: args.height, camera: None, sample_count: 4 };
        let scene = renderer.build_scene(&robot, &state.q, &options)?;
        if let Some([yaw, pitch, factor]) = state.camera {
            let framed = HeadlessRenderer::framing(&scene, &request, yaw, pitch);
            request.camera = Some((yaw, pitch, framed.distance * factor.max(1e-3)));
        }
        let image = renderer.render_scene(&scene, &request)?;
        let file = format!("step-{number:02}.png");
        let path = args.out.join(&file);
        std::fs::write(&path, image.png()?).map_err(|source| CliError::WriteFile { path, source })?;
        let _ =
            writeln!(toc, "<li><a href=\"#step-{number}\">{}</a></li>", escape_html(&lesson.steps[number - 1].title));
        sections.push_str(&step_html(&state, &robot.chain, &lesson, &file)?);
    }
    toc.push_str("</ol>\n");
    let html = format!(
        "<!doctype html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<meta name=\"viewport\" content=\"width=device-width\">\n\
         <title>{title}</title><style>{STYLE}</style></head>\n<body>\n<h1>{title}</h1>\n<p>{description}</p>\n\
         <p>Rows are [v; ω], linear first; radians and metres. Made with Jacobian Lab (<code>jaclab lesson {name}</code>).</p>\n\
         {toc}{sections}</body></html>\n",
        title = escape_html(&lesson.title),
        description = escape_html(&lesson.description),
        name = escape_html(&args.name),
    );
    let index = args.out.join("index.html");
    std::fs::write(&index, html).map_err(|source| CliError::WriteFile { path: index.clone(), source })?;
    Ok(Printed {
        text: format!("wrote {} steps to {} (open {})\n", lesson.len(), args.out.display(), index.display()),
        warnings: Vec::new(),
    })
}
