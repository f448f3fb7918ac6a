//! A lesson being written in the app's editor: its title, description and steps, with undo and
//! redo. Plain data (the editor's window is `app/lesson_editor.rs`): every edit goes through a
//! method here, and [`Draft::lesson`] reads the draft back through [`Lesson::parse`], so what the
//! editor downloads is exactly what the app, `jaclab lesson` and `set({lesson})` read.

use super::{Lesson, LessonError, Question, Step};

/// How many edits can be undone.
pub const UNDO_DEPTH: usize = 200;

#[derive(Debug, Clone, PartialEq)]
struct Snapshot {
    title: String,
    description: String,
    steps: Vec<Step>,
}

/// A lesson being written.
#[derive(Debug, Clone, PartialEq)]
pub struct Draft {
    /// The lesson's title.
    pub title: String,
    /// One paragraph for the lesson list.
    pub description: String,
    /// The steps so far (possibly none).
    pub steps: Vec<Step>,
    undo: Vec<Snapshot>,
    redo: Vec<Snapshot>,
}

impl Default for Draft {
    fn default() -> Self {
        Self::new()
    }
}

impl Draft {
    /// An empty lesson.
    pub fn new() -> Self {
        Self {
            title: "A new lesson".to_owned(),
            description: String::new(),
            steps: Vec::new(),
            undo: Vec::new(),
            redo: Vec::new(),
        }
    }

    /// A lesson to edit (its steps as written: a step says only what changes).
    pub fn from_lesson(lesson: &Lesson) -> Self {
        Self {
            title: lesson.title.clone(),
            description: lesson.description.clone(),
            steps: lesson.steps.clone(),
            ..Self::new()
        }
    }

    fn snapshot(&self) -> Snapshot {
        Snapshot { title: self.title.clone(), description: self.description.clone(), steps: self.steps.clone() }
    }

    fn restore(&mut self, s: Snapshot) {
        self.title = s.title;
        self.description = s.description;
        self.steps = s.steps;
    }

    /// Remembers the draft as it is, to undo the edit about to be made (the editor calls it
    /// once before a change, and once when a text field starts being edited).
    pub fn checkpoint(&mut self) {
        let now = self.snapshot();
        if self.undo.last() != Some(&now) {
            self.undo.push(now);
            if self.undo.len() > UNDO_DEPTH {
                self.undo.remove(0);
            }
        }
        self.redo.clear();
    }

    /// Undoes the last edit; `false` when there is none.
    pub fn undo(&mut self) -> bool {
        let Some(before) = self.undo.pop() else { return false };
        let now = self.snapshot();
        self.redo.push(now);
        self.restore(before);
        true
    }

    /// Redoes the last undone edit; `false` when there is none.
    pub fn redo(&mut self) -> bool {
        let Some(after) = self.redo.pop() else { return false };
        let now = self.snapshot();
        self.undo.push(now);
        self.restore(after);
        true
    }

    /// Whether there is an edit to undo.
    pub fn can_undo(&self) -> bool {
        !self.undo.is_empty()
    }

    /// Whether there is an undone edit to redo.
    pub fn can_redo(&self) -> bool {
        !self.redo.is_empty()
    }

    /// Inserts `step` after step `after` (0-based; `None`: at the end); returns its index.
    pub fn insert(&mut self, after: Option<usize>, step: Step) -> usize {
        self.checkpoint();
        let at = after.map_or(self.steps.len(), |i| (i + 1).min(self.steps.len()));
        self.steps.insert(at, step);
        at
    }

    /// Replaces step `i` by `step`.
    pub fn replace(&mut self, i: usize, step: Step) {
        if i < self.steps.len() {
            self.checkpoint();
            self.steps[i] = step;
        }
    }

    /// Moves step `i` one place earlier (`up`) or later; returns its new index.
    pub fn move_step(&mut self, i: usize, up: bool) -> usize {
        let j = if up { i.checked_sub(1) } else { (i + 1 < self.steps.len()).then_some(i + 1) };
        match j {
            Some(j) if i < self.steps.len() => {
                self.checkpoint();
                self.steps.swap(i, j);
                j
            }
            _ => i,
        }
    }

    /// Copies step `i` right after it; returns the copy's index.
    pub fn duplicate(&mut self, i: usize) -> usize {
        match self.steps.get(i).cloned() {
            Some(step) => self.insert(Some(i), step),
            None => i,
        }
    }

    /// Deletes step `i`.
    pub fn delete(&mut self, i: usize) {
        if i < self.steps.len() {
            self.checkpoint();
            self.steps.remove(i);
        }
    }

    /// Sets step `i`'s question (`None`: no question).
    pub fn set_question(&mut self, i: usize, question: Option<Question>) {
        if let Some(step) = self.steps.get(i)
            && step.question != question
        {
            self.checkpoint();
            self.steps[i].question = question;
        }
    }

    /// The draft as a lesson file (`"version": 1`).
    pub fn to_json(&self) -> String {
        super::file_json(&self.title, &self.description, &self.steps)
    }

    /// The draft read back as a lesson named `name`: every check a lesson file gets (an empty
    /// draft, a step that no longer fits its robot after a reorder, …) with the reason.
    pub fn lesson(&self, name: &str) -> Result<Lesson, LessonError> {
        Lesson::parse(name, &self.to_json())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn step(title: &str, robot: &str) -> Step {
        let json = format!(
            r#"{{"version": 1, "title": "t", "steps": [{{"title": "{title}", "text": "x", "robot": "{robot}"}}]}}"#
        );
        Lesson::parse("t", &json).unwrap().steps.remove(0)
    }

    #[test]
    fn edits_undo_and_redo_in_order() {
        let mut draft = Draft::new();
        assert!(draft.lesson("d").is_err(), "an empty draft is not a lesson yet");
        draft.insert(None, step("a", "scara"));
        draft.insert(None, step("b", "ur5"));
        draft.insert(Some(0), step("c", "planar2r"));
        let titles = |d: &Draft| d.steps.iter().map(|s| s.title.clone()).collect::<Vec<_>>();
        assert_eq!(titles(&draft), ["a", "c", "b"]);
        assert_eq!(draft.move_step(2, true), 1);
        assert_eq!(titles(&draft), ["a", "b", "c"]);
        assert_eq!(draft.move_step(0, true), 0, "the first step stays first");
        assert_eq!(draft.duplicate(1), 2);
        draft.delete(0);
        assert_eq!(titles(&draft), ["b", "b", "c"]);
        assert!(draft.undo());
        assert_eq!(titles(&draft), ["a", "b", "b", "c"]);
        assert!(draft.undo() && draft.undo());
        assert_eq!(titles(&draft), ["a", "c", "b"]);
        assert!(draft.redo());
        assert_eq!(titles(&draft), ["a", "b", "c"]);
        draft.delete(2);
        assert!(!draft.can_redo(), "a new edit forgets what was undone");
        let lesson = draft.lesson("d").unwrap();
        assert_eq!(lesson.steps, draft.steps);
        while draft.undo() {}
        assert!(draft.steps.is_empty());
    }
}
