//! Editing a robot file's text in place: new values for some keys, each line keeping its comment
//! (its citation) with a note of what changed, every other line untouched (what `calibrate`
//! writes).

use super::ParamError;

/// A new value for one key, and the note to put in front of its line's comment.
#[derive(Debug, Clone, PartialEq)]
pub struct Edit {
    /// Dotted key path.
    pub key: String,
    /// The new value, as TOML (`954.2`, `"toothed"`).
    pub value: String,
    /// The note (e.g. `FITTED by spinwing calibrate to f_wing_rev_s = 47 (was 1100)`).
    pub note: String,
}

/// Applies `edits` to the TOML `text`, keeping comments and layout; returns the new text.
pub fn edit_text(text: &str, edits: &[Edit]) -> Result<String, ParamError> {
    let fail = |m: String| ParamError::Serialize(m);
    let mut doc: toml_edit::DocumentMut = text
        .parse()
        .map_err(|e: toml_edit::TomlError| fail(format!("the robot file: {e}")))?;
    for e in edits {
        let parts: Vec<&str> = e.key.split('.').collect();
        let (last, tables) = parts
            .split_last()
            .ok_or_else(|| fail(format!("empty key in {e:?}")))?;
        let mut table = doc.as_table_mut();
        for t in tables {
            if !table.contains_key(t) {
                table.insert(t, toml_edit::Item::Table(toml_edit::Table::new()));
            }
            table = table
                .get_mut(t)
                .and_then(toml_edit::Item::as_table_mut)
                .ok_or_else(|| fail(format!("`{t}` of `{}` is not a table", e.key)))?;
        }
        let mut value: toml_edit::Value = e
            .value
            .parse()
            .map_err(|err| fail(format!("value `{}` of `{}`: {err}", e.value, e.key)))?;
        let old_comment = table
            .get(last)
            .and_then(toml_edit::Item::as_value)
            .and_then(|v| v.decor().suffix())
            .and_then(|s| s.as_str())
            .map(|s| s.trim().trim_start_matches('#').trim().to_string())
            .unwrap_or_default();
        let comment = if old_comment.is_empty() {
            format!("   # {}", e.note)
        } else {
            format!("   # {}; {old_comment}", e.note)
        };
        value.decor_mut().set_prefix(" ");
        value.decor_mut().set_suffix(comment);
        table.insert(last, toml_edit::Item::Value(value));
    }
    Ok(doc.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn edits_keep_every_other_line_and_the_edited_lines_citation() {
        let text = "# head\n[a]\nx = 1.0   # §II: one\ny = 2.0 # Table I\n";
        let out = edit_text(
            text,
            &[Edit {
                key: "a.x".into(),
                value: "3.5".into(),
                note: "FITTED (was 1)".into(),
            }],
        )
        .unwrap();
        assert!(out.contains("# head"), "{out}");
        assert!(out.contains("y = 2.0 # Table I"), "{out}");
        assert!(
            out.contains("x = 3.5   # FITTED (was 1); §II: one"),
            "{out}"
        );
    }
}
