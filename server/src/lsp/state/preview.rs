//! What the preview window asks of the documents: the material under the
//! editor's cursor, which an unpinned window follows, and the write-back
//! of a value moved in the window's panel, which becomes the parameter's
//! default in the document as one `workspace/applyEdit` (so one undo in
//! the editor). The write-back's text comes from the analysis
//! (`ide::parameter_edit`); here it becomes an LSP edit.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use mdl_analysis::ide::parameter_edit::EditedValue;
use tower_lsp_server::ls_types::{Position, TextEdit, Uri, WorkspaceEdit};

use super::State;
use crate::lsp::positions;

impl State {
    /// The module and name of the material whose declaration holds the
    /// position.
    pub fn material_at(&self, uri: &Uri, position: Position) -> Option<(PathBuf, String)> {
        let file = self.file_of(uri)?;
        let text = self.lines(file);
        let offset = positions::offset(text, position, self.encoding());
        let item = self.host.outline(file).into_iter().find(|entry| {
            entry.material && entry.range.start <= offset && offset <= entry.range.end
        })?;
        Some((Self::path_of(uri)?, item.name))
    }

    /// The edit that writes `value` (a panel value of the live link:
    /// a number, `[r, g, b]`, a bool, `{"int": N}` or `{"enum": NAME}`)
    /// as the default of `parameter` of `material` in `module`.
    pub fn write_back_edit(
        &self,
        module: &Path,
        material: &str,
        parameter: &str,
        value: &serde_json::Value,
    ) -> Result<WorkspaceEdit, String> {
        let value = edited_value(value)?;
        let module = std::fs::canonicalize(module).unwrap_or_else(|_| module.to_path_buf());
        let file = *self
            .by_path
            .get(&module)
            .ok_or_else(|| format!("{} is no module the server knows", module.display()))?;
        if self.is_read_only(file) {
            return Err(format!(
                "{} is read-only (a standard module or a module in an archive)",
                module.display()
            ));
        }
        let edit = self
            .host
            .parameter_default_edit(file, material, parameter, &value)?;
        let text = self.lines(file);
        let uri = Uri::from_file_path(&module)
            .ok_or_else(|| format!("{} has no file URI", module.display()))?;
        #[allow(clippy::mutable_key_type)]
        let changes = HashMap::from([(
            uri,
            vec![TextEdit::new(
                positions::range(text, &edit.range, self.encoding()),
                edit.text,
            )],
        )]);
        Ok(WorkspaceEdit::new(changes))
    }
}

fn edited_value(value: &serde_json::Value) -> Result<EditedValue, String> {
    use serde_json::Value;
    let number = |value: &Value| value.as_f64();
    Ok(match value {
        Value::Bool(b) => EditedValue::Bool(*b),
        Value::Number(n) => EditedValue::Float(n.as_f64().unwrap_or(f64::NAN)),
        Value::Array(channels) if channels.len() == 3 => {
            let channels: Option<Vec<f64>> = channels.iter().map(number).collect();
            let [r, g, b] = channels
                .as_deref()
                .and_then(|c| <[f64; 3]>::try_from(c).ok())
                .ok_or("a colour's channels are numbers")?;
            EditedValue::Color([r, g, b])
        }
        Value::Object(object) if object.contains_key("int") => EditedValue::Int(
            object["int"]
                .as_i64()
                .ok_or("an int value is a whole number")?,
        ),
        Value::Object(object) if object.contains_key("enum") => EditedValue::Enum(
            object["enum"]
                .as_str()
                .ok_or("an enum value is a name")?
                .to_string(),
        ),
        other => return Err(format!("{other} is no value of the panel")),
    })
}
