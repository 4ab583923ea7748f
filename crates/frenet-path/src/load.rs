//! Loading the `[path]` table of a scenario or path file.

use serde::Deserialize;

use crate::error::PathError;
use crate::path::Path;
use crate::spec::PathSpec;

#[derive(Deserialize)]
struct FileRoot {
    path: Option<PathSpec>,
}

/// 1-based line of a byte offset.
fn line_of(text: &str, offset: usize) -> usize {
    text.as_bytes()[..offset.min(text.len())]
        .iter()
        .filter(|&&b| b == b'\n')
        .count()
        + 1
}

/// Parses the `[path]` table of TOML `text` (other top-level tables are ignored). `file` is
/// used in messages only.
pub fn parse_path_toml(text: &str, file: &std::path::Path) -> Result<PathSpec, PathError> {
    let parse_err = |field: String, message: String| PathError::Parse {
        file: file.to_path_buf(),
        field,
        message,
    };
    let de = toml::Deserializer::parse(text).map_err(|e| {
        let line = e
            .span()
            .map(|s| format!(" (line {})", line_of(text, s.start)));
        parse_err(
            "toml".into(),
            format!(
                "{}{}",
                crate::error::plain_serde_message(e.message()),
                line.unwrap_or_default()
            ),
        )
    })?;
    let root: FileRoot = serde_path_to_error::deserialize(de).map_err(|e| {
        let field = e.path().to_string();
        let inner = e.into_inner();
        let line = inner
            .span()
            .map(|s| format!(" (line {})", line_of(text, s.start)))
            .unwrap_or_default();
        let field = if field == "." {
            "path".to_string()
        } else {
            field
        };
        parse_err(
            field,
            format!(
                "{}{line}",
                crate::error::plain_serde_message(inner.message())
            ),
        )
    })?;
    root.path.ok_or_else(|| {
        parse_err(
            "path".into(),
            "no [path] table in this file (add one, see docs/path.md)".into(),
        )
    })
}

/// Reads a TOML file, takes its `[path]` table and builds the path. Errors name the file and
/// the field.
pub fn load_path_file(file: &std::path::Path) -> Result<Path, PathError> {
    let text = std::fs::read_to_string(file).map_err(|error| PathError::Io {
        file: file.to_path_buf(),
        error,
    })?;
    let spec = parse_path_toml(&text, file)?;
    spec.build().map_err(|e| match e {
        PathError::Io { .. } | PathError::Parse { .. } => e,
        other => PathError::Parse {
            file: file.to_path_buf(),
            field: other.field().to_string(),
            message: other.detail(),
        },
    })
}
