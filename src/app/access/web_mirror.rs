//! The parallel DOM of the web page (wasm32 only): the elements of [`super::aria`] in
//! `#jaclab_a11y` over the canvas, transparent and placed where their widgets are (so a screen
//! reader's highlight and touch exploration land on them), updated from each pass's AccessKit
//! tree, with only what changed touched. Focus, clicks, keys and typing in them go back to
//! egui as AccessKit action requests and key events ([`feed`], called by the plugin before
//! each pass).
//!
//! Every string goes in with `textContent`, `setAttribute` or the `value` property: text from a
//! lesson or a URDF is never parsed as markup.

use std::cell::{Cell, RefCell};

use eframe::egui;
use egui::accesskit::{Action, ActionData, ActionRequest, NodeId, TreeId, TreeUpdate};
use wasm_bindgen::{JsCast, prelude::*};

use super::aria::{Control, Element, Mirror, slider_key};

/// One mirrored element: its DOM element and what it shows.
struct Shown {
    dom: web_sys::HtmlElement,
    element: Element,
    /// Where it was placed: left, top, width, height in CSS pixels from its parent's top left.
    placed: Option<[f64; 4]>,
}

/// The mirror's state on the page.
struct DomMirror {
    container: web_sys::HtmlElement,
    /// The elements shown, in the order of `last`'s (`None` where the page refused one).
    shown: Vec<Option<Shown>>,
    /// The last tree, for the keys of a slider (its value and limits).
    last: Mirror,
    /// Events for egui's coming passes, a batch per DOM event and a batch per pass (so that a
    /// typed answer is in the field before the Enter that checks it, on a slow frame too).
    inbox: std::collections::VecDeque<Vec<egui::Event>>,
    /// The nodes the browser focused and egui was asked to focus, oldest first, until egui's
    /// focus reaches the newest: a slow frame must not pull the focus back to an older one.
    asked: Vec<NodeId>,
    /// The modifiers egui was told are held.
    held: egui::Modifiers,
    /// Milliseconds the last update took (the ARIA mapping and the DOM changes).
    last_ms: f64,
    /// The running app's context (replaced when the renderer starts again).
    ctx: Option<egui::Context>,
}

thread_local! {
    static MIRROR: RefCell<Option<DomMirror>> = const { RefCell::new(None) };
    /// Whether this frame's tree waits for the next frame's ([`wait_a_frame`]).
    static WAIT: Cell<bool> = const { Cell::new(false) };
}

/// Leaves the page's mirror as it is in this frame, and asks for another frame whose tree it
/// shows: the app's first picture (a long frame on a software renderer: new text everywhere,
/// SwiftShader's first draws) is drawn without also making the mirror's elements (50–85 ms in
/// a profile of a cold start under SwiftShader), which come one frame later (benches/README.md).
pub fn wait_a_frame() {
    WAIT.with(|w| w.set(true));
}

fn document() -> Option<web_sys::Document> {
    web_sys::window()?.document()
}

/// The node an element stands for (`data-node`).
fn node_of(target: Option<web_sys::EventTarget>) -> Option<(NodeId, web_sys::HtmlElement)> {
    let element = target?.dyn_into::<web_sys::HtmlElement>().ok()?;
    let id = element.dataset().get("node")?.parse::<u64>().ok()?;
    Some((NodeId(id), element))
}

fn request(action: Action, node: NodeId, data: Option<ActionData>) -> egui::Event {
    egui::Event::AccessKitActionRequest(ActionRequest { action, target_tree: TreeId::ROOT, target_node: node, data })
}

fn key(key: egui::Key, modifiers: egui::Modifiers, pressed: bool) -> egui::Event {
    egui::Event::Key { key, physical_key: None, pressed, repeat: false, modifiers }
}

fn modifiers(event: &web_sys::KeyboardEvent) -> egui::Modifiers {
    egui::Modifiers {
        alt: event.alt_key(),
        ctrl: event.ctrl_key(),
        shift: event.shift_key(),
        mac_cmd: event.meta_key(),
        command: event.ctrl_key() || event.meta_key(),
    }
}

/// Queues `events` for egui's next pass and asks for it.
fn send(events: impl IntoIterator<Item = egui::Event>) {
    MIRROR.with(|m| {
        // (Never while the mirror is being updated: an event it caused itself is not the user's.)
        if let Ok(mut slot) = m.try_borrow_mut()
            && let Some(mirror) = slot.as_mut()
        {
            mirror.inbox.push_back(events.into_iter().collect());
            if let Some(ctx) = &mirror.ctx {
                ctx.request_repaint();
            }
        }
    });
}

/// The mirrored element of `node`, as last shown.
fn element_of(node: NodeId) -> Option<Element> {
    MIRROR.with(|m| m.try_borrow().ok()?.as_ref().and_then(|mirror| mirror.last.get(node).cloned()))
}

fn on_focus(event: web_sys::Event) {
    let Some((node, _)) = node_of(event.target()) else { return };
    // (A focus the mirror gave itself, to follow egui's, is not asked for again.)
    let Some(focused) = MIRROR.with(|m| {
        let mut slot = m.try_borrow_mut().ok()?;
        let mirror = slot.as_mut()?;
        mirror.asked.push(node);
        Some(mirror.last.focus)
    }) else {
        return;
    };
    if focused != Some(node) {
        // A widget out of the window (scrolled out of its panel) is scrolled into view with
        // the focus: egui does not follow a focus it is given (WCAG 2.4.11, focus not obscured).
        let height = web_sys::window().and_then(|w| w.inner_height().ok()).and_then(|h| h.as_f64());
        let hidden = element_of(node)
            .zip(height)
            .is_some_and(|(e, height)| e.bounds[1] < 0.0 || e.bounds[1] + e.bounds[3] > height);
        if hidden {
            send([request(Action::Focus, node, None), request(Action::ScrollIntoView, node, None)]);
        } else {
            send([request(Action::Focus, node, None)]);
        }
        // A pass with nothing in it: egui lets a widget keep keys of its own (the view's
        // arrows) only from the pass after the one that focused it.
        send([]);
    }
}

fn on_click(event: web_sys::Event) {
    let Some((node, _)) = node_of(event.target()) else { return };
    if element_of(node).is_some_and(|e| e.control == Control::Press) {
        event.prevent_default();
        send([request(Action::Focus, node, None), request(Action::Click, node, None)]);
    }
}

fn on_input(event: web_sys::Event) {
    let Some((node, element)) = node_of(event.target()) else { return };
    let Ok(input) = element.dyn_into::<web_sys::HtmlInputElement>() else { return };
    let text = input.value();
    // Select the widget's text and replace it with the field's (typing, pasting, dictation and
    // assistive technology's edits alike).
    let mut events = vec![request(Action::Focus, node, None), key(egui::Key::A, egui::Modifiers::COMMAND, true)];
    if text.is_empty() {
        events.push(key(egui::Key::Backspace, egui::Modifiers::NONE, true));
    } else {
        events.push(egui::Event::Text(text));
    }
    send(events);
}

fn on_keydown(event: web_sys::Event) {
    let Ok(event) = event.dyn_into::<web_sys::KeyboardEvent>() else { return };
    let Some((node, _)) = node_of(event.target()) else { return };
    let Some(element) = element_of(node) else { return };
    let name = event.key();
    if name == "Tab" {
        // The browser moves the focus (and out of the app at its end: no keyboard trap).
        return;
    }
    let mods = modifiers(&event);
    let press_and_release = |k: egui::Key| [key(k, mods, true), key(k, mods, false)];
    let handled: Option<Vec<egui::Event>> = match element.control {
        Control::Press if name == "Enter" || name == " " => {
            Some(vec![request(Action::Focus, node, None), request(Action::Click, node, None)])
        }
        Control::Slider { now, min, max, step } => slider_key(&name, event.shift_key(), now, min, max, step)
            .map(|value| vec![request(Action::SetValue, node, Some(ActionData::NumericValue(value)))]),
        Control::Text => match name.as_str() {
            "Enter" | "Escape" => egui::Key::from_name(&name).map(|k| press_and_release(k).to_vec()),
            "ArrowLeft" | "ArrowRight" if mods.alt => None,
            // The field edits itself; its `input` event tells egui.
            _ => return,
        },
        Control::Keys => egui::Key::from_name(&name).map(|k| press_and_release(k).to_vec()),
        _ => None,
    };
    let handled = handled.or_else(|| match name.as_str() {
        // Keys the app answers wherever the focus is: close a window, the shortcuts, a lesson step.
        "Escape" | "?" => egui::Key::from_name(&name).map(|k| press_and_release(k).to_vec()),
        "ArrowLeft" | "ArrowRight" if mods.alt => egui::Key::from_name(&name).map(|k| press_and_release(k).to_vec()),
        _ => None,
    });
    if let Some(events) = handled {
        event.prevent_default();
        event.stop_propagation();
        send(events);
    }
}

fn listen(target: &web_sys::EventTarget, name: &str, f: fn(web_sys::Event)) {
    let closure = Closure::<dyn FnMut(web_sys::Event)>::new(f);
    if target.add_event_listener_with_callback(name, closure.as_ref().unchecked_ref()).is_ok() {
        // The container lives as long as the page.
        closure.forget();
    }
}

/// The mirror's container (`#jaclab_a11y` of index.html, made if missing) with its listeners;
/// the canvas and eframe's text agent leave the Tab order and the accessibility tree (the
/// mirror stands for what they draw).
fn start() -> Option<DomMirror> {
    let document = document()?;
    let container = match document.get_element_by_id("jaclab_a11y") {
        Some(e) => e,
        None => {
            let e = document.create_element("div").ok()?;
            e.set_id("jaclab_a11y");
            document.body()?.append_child(&e).ok()?;
            e
        }
    };
    let container = container.dyn_into::<web_sys::HtmlElement>().ok()?;
    listen(&container, "focusin", on_focus);
    listen(&container, "click", on_click);
    listen(&container, "keydown", on_keydown);
    listen(&container, "input", on_input);
    // Tab on the canvas (focused by a click) moves the browser's focus into the mirror, rather
    // than egui's focus inside the canvas: eframe would take the key, and a keyboard user could
    // never leave the app. Caught on the way down, before eframe's listener on the canvas.
    let closure = Closure::<dyn FnMut(web_sys::Event)>::new(|event: web_sys::Event| {
        let is_tab = event.dyn_ref::<web_sys::KeyboardEvent>().is_some_and(|k| k.key() == "Tab");
        let on_canvas = event
            .target()
            .and_then(|t| t.dyn_into::<web_sys::Element>().ok())
            .is_some_and(|e| e.id() == "jaclab_canvas" || e.get_attribute("data-jaclab-agent").is_some());
        if is_tab && on_canvas {
            event.stop_propagation();
        }
    });
    let options = web_sys::AddEventListenerOptions::new();
    options.set_capture(true);
    if document
        .add_event_listener_with_callback_and_add_event_listener_options(
            "keydown",
            closure.as_ref().unchecked_ref(),
            &options,
        )
        .is_ok()
    {
        closure.forget();
    }
    Some(DomMirror {
        container,
        shown: Vec::new(),
        last: Mirror::default(),
        inbox: std::collections::VecDeque::new(),
        asked: Vec::new(),
        held: egui::Modifiers::NONE,
        last_ms: 0.0,
        ctx: None,
    })
}

/// Sets attribute `name` of `element` to `value` unless it has it already (this runs every pass:
/// no DOM write when nothing changed).
fn ensure_attribute(element: &web_sys::Element, name: &str, value: &str) {
    if element.get_attribute(name).as_deref() != Some(value) {
        let _ = element.set_attribute(name, value);
    }
}

/// Keeps the canvas and eframe's text agent out of the Tab order and the accessibility tree
/// (checked every pass: a renderer started again after a lost GPU makes them anew).
fn hide_canvas(document: &web_sys::Document) {
    if let Some(canvas) = document.get_element_by_id("jaclab_canvas") {
        ensure_attribute(&canvas, "tabindex", "-1");
        ensure_attribute(&canvas, "aria-hidden", "true");
        if let Some(parent) = canvas.parent_element() {
            let inputs = parent.children();
            for i in 0..inputs.length() {
                if let Some(e) = inputs.item(i)
                    && e.tag_name() == "INPUT"
                    && e.get_attribute("type").as_deref() == Some("text")
                {
                    ensure_attribute(&e, "tabindex", "-1");
                    ensure_attribute(&e, "aria-hidden", "true");
                    ensure_attribute(&e, "data-jaclab-agent", "");
                }
            }
        }
    }
}

/// Puts this pass's tree into the page.
pub fn apply(update: &TreeUpdate, ctx: &egui::Context) {
    if WAIT.with(|w| w.replace(false)) {
        ctx.request_repaint();
        return;
    }
    let focus = MIRROR.with(|m| {
        let mut slot = m.try_borrow_mut().ok()?;
        if slot.is_none() {
            *slot = start();
        }
        let mirror = slot.as_mut()?;
        if mirror.ctx.as_ref() != Some(ctx) {
            mirror.ctx = Some(ctx.clone());
        }
        let started = crate::app::web::now_ms();
        let focus = document().and_then(|document| mirror.update(&document, Mirror::from_update(update)));
        mirror.last_ms = crate::app::web::now_ms() - started;
        focus
    });
    // Focused once the mirror is no longer borrowed: focusing fires `focusin` at once.
    if let Some(target) = focus {
        let options = web_sys::FocusOptions::new();
        options.set_prevent_scroll(true);
        let _ = target.focus_with_options(&options);
    }
}

/// Hands the mirror's events to egui's pass, and tells egui it has the keyboard while the
/// focus is in the mirror.
pub fn feed(input: &mut egui::RawInput) {
    MIRROR.with(|m| {
        if let Ok(mut slot) = m.try_borrow_mut()
            && let Some(mirror) = slot.as_mut()
        {
            // egui reads the modifiers held (Shift+arrows in the view) from `ModifiersChanged`,
            // not from each key event: held for the batch's pass, released in the next.
            let mut held = egui::Modifiers::NONE;
            // A focus that a later one replaces is dropped (Tab pressed many times while a slow
            // frame draws).
            let focus_only = |b: &Vec<egui::Event>| {
                b.iter().all(|e| {
                    matches!(e, egui::Event::AccessKitActionRequest(r)
                        if matches!(r.action, Action::Focus | Action::ScrollIntoView))
                })
            };
            let run = mirror.inbox.iter().take_while(|b| focus_only(b)).count();
            if run > 2
                && let Some(last) = (0..run).rev().find(|&i| !mirror.inbox[i].is_empty())
            {
                let keep = mirror.inbox[last].clone();
                mirror.inbox.drain(..run);
                mirror.inbox.push_front(Vec::new());
                mirror.inbox.push_front(keep);
            }
            // (A focus and the keys after it stay in two passes: the widget that takes the
            // focus says in its first pass which keys are its own, e.g. the view's arrows.)
            if let Some(batch) = mirror.inbox.pop_front() {
                held = batch
                    .iter()
                    .rev()
                    .find_map(|e| match e {
                        egui::Event::Key { modifiers, .. } => Some(*modifiers),
                        _ => None,
                    })
                    .unwrap_or_default();
                if held != mirror.held {
                    input.events.push(egui::Event::ModifiersChanged(held));
                }
                input.events.extend(batch);
            } else if mirror.held != egui::Modifiers::NONE {
                input.events.push(egui::Event::ModifiersChanged(egui::Modifiers::NONE));
            }
            mirror.held = held;
            if !mirror.inbox.is_empty()
                && let Some(ctx) = &mirror.ctx
            {
                ctx.request_repaint();
            }
            let active = document().and_then(|d| d.active_element());
            if active.is_some_and(|a| mirror.container.contains(Some(&a))) {
                input.focused = true;
            }
        }
    });
}

/// How many elements the mirror shows and how long its last update took (milliseconds).
pub fn stats() -> Option<(usize, f64)> {
    MIRROR.with(|m| m.try_borrow().ok()?.as_ref().map(|mirror| (mirror.shown.iter().flatten().count(), mirror.last_ms)))
}

impl DomMirror {
    /// Shows `next`; returns the element the focus should move to, if any.
    fn update(&mut self, document: &web_sys::Document, next: Mirror) -> Option<web_sys::HtmlElement> {
        hide_canvas(document);
        let active = document.active_element();
        let had_focus = active.as_ref().is_some_and(|a| self.container.contains(Some(a)));
        let focused_before = active
            .as_ref()
            .and_then(|a| a.dyn_ref::<web_sys::HtmlElement>())
            .and_then(|a| a.dataset().get("node").and_then(|n| n.parse::<u64>().ok()).map(NodeId));
        // Each element with what it showed last time (found by its node), placed relative to its
        // parent (an element without bounds sits at the canvas's corner).
        let mut old: Vec<Option<Shown>> = std::mem::take(&mut self.shown);
        let mut shown: Vec<Option<Shown>> = Vec::with_capacity(next.elements.len());
        for (i, element) in next.elements.iter().enumerate() {
            let before = self.last.index.get(&element.id).and_then(|&k| old.get_mut(k)).and_then(Option::take);
            let origin =
                next.parents[i].map_or([0.0, 0.0], |p| [next.elements[p].bounds[0], next.elements[p].bounds[1]]);
            shown.push(show(document, element, origin, before));
        }
        // Elements that went away (their widget is not shown any more).
        let gone: Vec<NodeId> = old
            .into_iter()
            .flatten()
            .map(|s| {
                s.dom.remove();
                s.element.id
            })
            .collect();
        // Children in order, under their parents; the root in the container.
        if let Some(Some(root)) = shown.first()
            && root.dom.parent_element().as_ref() != Some(self.container.as_ref())
        {
            let _ = self.container.append_child(&root.dom);
        }
        for (element, parent) in next.elements.iter().zip(&shown) {
            let Some(parent) = parent else { continue };
            let kids = parent.dom.children();
            let mut at = 0;
            for child in &element.children {
                let Some(Some(child)) = next.index.get(child).map(|&k| &shown[k]) else { continue };
                let here = kids.item(at);
                if here.as_ref() != Some(child.dom.as_ref()) {
                    let _ = parent.dom.insert_before(&child.dom, here.as_ref().map(|e| e.as_ref()));
                }
                at += 1;
            }
        }
        // The focus follows egui's where the keyboard is in the mirror and egui moved it itself
        // (a window that opened, a list that took the focus), not where egui is still catching
        // up with the browser's; a focused element that went away hands it to the next one.
        let caught_up = next.focus.is_some_and(|f| self.asked.last() == Some(&f));
        let ours = next.focus.is_some_and(|f| self.asked.contains(&f));
        if caught_up || self.asked.len() > 32 {
            self.asked.clear();
        }
        let moved_by_egui = next.focus != self.last.focus && !ours && self.asked.is_empty();
        let lost = focused_before.is_some_and(|f| gone.contains(&f));
        if (had_focus && moved_by_egui) || lost {
            let wanted = next
                .focus
                .filter(|f| next.elements.first().map(|r| r.id) != Some(*f))
                .and_then(|f| next.index.get(&f))
                .and_then(|&k| shown[k].as_ref());
            let target = match wanted {
                Some(w) if w.element.focusable => Some(w.dom.clone()),
                // The control where the lost one was (about: the list changed around it).
                _ if lost => {
                    let was = focused_before.and_then(|f| self.last.index.get(&f)).copied().unwrap_or(0);
                    let from = was.min(shown.len().saturating_sub(1));
                    let after = shown[from..].iter().flatten().find(|s| s.element.focusable);
                    after.or_else(|| shown.iter().flatten().find(|s| s.element.focusable)).map(|s| s.dom.clone())
                }
                _ => None,
            };
            let target = target.filter(|t| active.as_ref() != Some(t.as_ref()));
            self.shown = shown;
            self.last = next;
            return target;
        }
        self.shown = shown;
        self.last = next;
        None
    }
}

/// Creates or updates the DOM element of `element` (`before`: what it showed last time; its
/// parent's top left at `origin`).
fn show(document: &web_sys::Document, element: &Element, origin: [f64; 2], before: Option<Shown>) -> Option<Shown> {
    let (dom, before, placed) = match before {
        Some(s) if s.element.tag == element.tag => (s.dom, Some(s.element), s.placed),
        old => {
            let dom = document.create_element(element.tag).ok()?.dyn_into::<web_sys::HtmlElement>().ok()?;
            let _ = dom.dataset().set("node", &element.id.0.to_string());
            if element.tag == "input" {
                let _ = dom.set_attribute("type", "text");
                let _ = dom.set_attribute("autocomplete", "off");
            }
            if let Some(old) = old {
                let _ = old.dom.replace_with_with_node_1(&dom);
            }
            (dom, None, None)
        }
    };
    let before = before.as_ref();
    if before.map(|b| &b.attributes) != Some(&element.attributes) {
        if let Some(b) = before {
            for (name, _) in &b.attributes {
                if element.attribute(name).is_none() {
                    let _ = dom.remove_attribute(name);
                }
            }
        }
        for (name, value) in &element.attributes {
            if before.and_then(|b| b.attribute(name)) != Some(value.as_str()) {
                let _ = dom.set_attribute(name, value);
            }
        }
    }
    // A leaf's words; an element with children is named by them instead (its text would
    // replace them).
    if element.children.is_empty() {
        if before.map(|b| &b.text) != Some(&element.text) {
            dom.set_text_content(element.text.as_deref());
        }
    } else if element.attribute("aria-label").is_none() {
        match &element.text {
            Some(t) => {
                let _ = dom.set_attribute("aria-label", t);
            }
            None => {
                let _ = dom.remove_attribute("aria-label");
            }
        }
    }
    if let (Some(value), Some(input)) = (&element.value, dom.dyn_ref::<web_sys::HtmlInputElement>())
        && input.value() != *value
    {
        input.set_value(value);
    }
    if before.map(|b| b.focusable) != Some(element.focusable) {
        if element.focusable {
            dom.set_tab_index(0);
        } else if element.tag == "input" {
            dom.set_tab_index(-1);
        } else {
            let _ = dom.remove_attribute("tabindex");
        }
    }
    let b = element.bounds;
    let at = [b[0] - origin[0], b[1] - origin[1], b[2], b[3]];
    if placed != Some(at) {
        let style = dom.style();
        for (property, v) in [("left", at[0]), ("top", at[1]), ("width", at[2].max(0.0)), ("height", at[3].max(0.0))] {
            let _ = style.set_property(property, &format!("{v:.1}px"));
        }
    }
    Some(Shown { dom, element: element.clone(), placed: Some(at) })
}
