//! The page: the template with the stylesheet, the script and the data put in.

use crate::{ViewError, ViewOptions, ViewRun};

const TEMPLATE: &str = include_str!("assets/view.html");
const STYLE: &str = include_str!("assets/view.css");
const SCRIPT: &str = include_str!("assets/view.js");

/// Text safe inside an HTML element.
fn escape_html(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// The self-contained page replaying `runs` (overlaid, in the compare colours).
pub fn render_html(runs: &[ViewRun], opts: &ViewOptions) -> Result<String, ViewError> {
    let data = crate::view_data(runs, opts)?;
    // Inside <script type="application/json"> no "</script" may end the element early and no
    // "<!--" start the parser's escaped states (a label "</script>"): every '<' (only ever
    // inside a JSON string) is written as the same string's escape \u003c.
    let json = serde_json::to_string(&data)
        .expect("a JSON value serializes")
        .replace('<', "\\u003c");
    let labels: Vec<&str> = runs.iter().map(|r| r.label.as_str()).collect();
    let title = escape_html(&labels.join(" vs "));
    Ok(fill(
        TEMPLATE,
        &[
            ("{{title}}", &title),
            ("{{style}}", STYLE),
            ("{{script}}", SCRIPT),
            ("{{data}}", &json),
        ],
    ))
}

/// The template with each placeholder replaced in one pass over the template only (a label
/// that reads "{{script}}" stays text).
fn fill(template: &str, values: &[(&str, &str)]) -> String {
    let mut out =
        String::with_capacity(template.len() + values.iter().map(|v| v.1.len()).sum::<usize>());
    let mut rest = template;
    while let Some(start) = rest.find("{{") {
        out.push_str(&rest[..start]);
        let tail = &rest[start..];
        match values.iter().find(|(k, _)| tail.starts_with(k)) {
            Some((k, v)) => {
                out.push_str(v);
                rest = &tail[k.len()..];
            }
            None => {
                out.push_str("{{");
                rest = &tail[2..];
            }
        }
    }
    out.push_str(rest);
    out
}
