//! Accessible tables of matrices: egui grids whose nodes a screen reader reads as a table
//! (a row node per row, row and column headers, a cell per entry). The Jacobian panel and the
//! side-by-side window use them.

use eframe::egui;
use egui::accesskit::Role;

/// A row of an accessible table (`key` tells it from the others): a node with no pixels of its
/// own, with role `Row`; [`in_row`] puts cells under it.
pub fn table_row(ui: &mut egui::Ui, key: &str) -> egui::Id {
    let id = ui.scope_id().with(("table row", key));
    let response = ui.interact(egui::Rect::NOTHING, id, egui::Sense::hover());
    response.ctx.accesskit_node_builder(id, |node| node.set_role(Role::Row));
    id
}

/// Adds a cell (`add`) whose node belongs to the table row `row`.
pub fn in_row<R>(ui: &mut egui::Ui, row: egui::Id, add: impl FnOnce(&mut egui::Ui) -> R) -> R {
    ui.scope_builder(egui::UiBuilder::new().accessibility_parent(row), add).inner
}

/// Gives the label `response` the table role `role` (a cell, a row or column header), named by
/// its own text (so that it reads, and is found, by its words whatever its role).
pub fn cell(response: &egui::Response, role: Role) {
    response.ctx.accesskit_node_builder(response.id, |node| {
        let text = node.value().map(str::to_owned);
        node.set_role(role);
        if let Some(text) = text.filter(|t| !t.is_empty()) {
            node.set_label(text);
        }
    });
}

/// `m` as an accessible, striped grid with the row labels `rows` and the column labels
/// `columns`, captioned `caption` for a screen reader; entries as `text`.
pub fn matrix_table(
    ui: &mut egui::Ui,
    id: &str,
    caption: &str,
    (nrows, ncols): (usize, usize),
    rows: &[&str],
    columns: &[String],
    text: impl Fn(usize, usize) -> String,
) {
    let table = egui::UiBuilder::new().accessibility_role(Role::Table).accessibility_label(caption);
    ui.scope_builder(table, |ui| {
        egui::Grid::new(id).striped(true).show(ui, |ui| {
            // (Rows keyed by the table's id too: several tables may share a parent.)
            let header = table_row(ui, &format!("{id} columns"));
            in_row(ui, header, |ui| cell(&ui.label(""), Role::Cell));
            for c in columns {
                cell(&in_row(ui, header, |ui| ui.strong(c)), Role::ColumnHeader);
            }
            ui.end_row();
            for (r, label) in rows.iter().enumerate().take(nrows) {
                let row = table_row(ui, &format!("{id} {label}"));
                cell(&in_row(ui, row, |ui| ui.strong(*label)), Role::RowHeader);
                for c in 0..ncols {
                    cell(&in_row(ui, row, |ui| ui.monospace(text(r, c))), Role::Cell);
                }
                ui.end_row();
            }
        });
    });
}
