//! The top level of a YAML document, read as `map_server`'s yaml-cpp reads it: every YAML
//! form (block and flow mappings and lists, comments, quoted scalars, anchors and aliases,
//! tags, directives and document markers), through an event parser so that every value
//! keeps its line. Only the first document is read, as `YAML::LoadFile` does.
//!
//! Nothing here recurses: events are consumed in a loop, and collections nested deeper than
//! [`MAX_YAML_DEPTH`] are refused before the parser is asked for more, so input such as
//! 100 000 `[` can neither overflow the stack nor make the parser hold a deep state stack.

use std::collections::HashMap;
use std::path::Path;

use saphyr_parser::{Event, Parser, ScalarStyle, ScanError, Span, StrInput};

use crate::GridError;
use crate::files::quote;

/// Deepest nesting of YAML collections (mappings and lists) accepted in a `map_server`
/// YAML file; the keys it uses are one level deep (`origin` two), and other keys are skipped
/// up to this depth.
pub const MAX_YAML_DEPTH: usize = 64;

/// A scalar as written: its text (quotes removed, escapes resolved), whether it was plain
/// (unquoted, so `~`, `null` and nothing mean null) and its line.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Scalar {
    pub(crate) text: String,
    pub(crate) plain: bool,
    pub(crate) line: usize,
}

impl Scalar {
    /// YAML's null: an empty, `~` or `null` plain scalar.
    pub(crate) fn is_null(&self) -> bool {
        self.plain && matches!(self.text.as_str(), "" | "~" | "null" | "Null" | "NULL")
    }
}

/// A top-level value: a scalar, a list of scalars, or something else (described for
/// messages).
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Value {
    Scalar(Scalar),
    List(Vec<Scalar>),
    Other(&'static str),
}

/// One `key: value` pair of the top-level mapping.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Entry {
    pub(crate) key: String,
    pub(crate) line: usize,
    pub(crate) value: Value,
}

struct Reader<'a> {
    parser: Parser<'a, StrInput<'a>>,
    file: &'a Path,
    depth: usize,
    anchors: HashMap<usize, Value>,
}

fn scan_error(file: &Path, e: &ScanError) -> GridError {
    GridError::parse(file, e.marker().line(), format!("expected YAML: {}", e.info()))
}

impl<'a> Reader<'a> {
    fn next(&mut self) -> Result<(Event<'a>, Span), GridError> {
        match self.parser.next_event() {
            Some(Ok(event)) => Ok(event),
            Some(Err(e)) => Err(scan_error(self.file, &e)),
            None => Err(GridError::parse(self.file, 0, "expected YAML: unexpected end of the stream")),
        }
    }

    fn enter(&mut self, line: usize) -> Result<(), GridError> {
        self.depth += 1;
        if MAX_YAML_DEPTH < self.depth {
            return Err(GridError::parse(
                self.file,
                line,
                format!("expected YAML nested at most {MAX_YAML_DEPTH} collections deep (MAX_YAML_DEPTH)"),
            ));
        }
        Ok(())
    }

    /// Skips the rest of a collection whose start event was just read (depth already
    /// entered).
    fn skip_rest(&mut self) -> Result<(), GridError> {
        let floor = self.depth - 1;
        while floor < self.depth {
            let (event, span) = self.next()?;
            match event {
                Event::SequenceStart(..) | Event::MappingStart(..) => self.enter(span.start.line())?,
                Event::SequenceEnd | Event::MappingEnd => self.depth -= 1,
                Event::StreamEnd | Event::DocumentEnd => {
                    return Err(GridError::parse(self.file, span.start.line(), "expected YAML: unclosed collection"));
                }
                _ => {}
            }
        }
        Ok(())
    }

    fn remember(&mut self, anchor: usize, value: &Value) {
        if anchor != 0 {
            self.anchors.insert(anchor, value.clone());
        }
    }

    fn alias(&self, id: usize) -> Value {
        self.anchors.get(&id).cloned().unwrap_or(Value::Other("an alias"))
    }

    /// The value whose first event is `event`.
    fn value(&mut self, event: Event<'a>, span: Span) -> Result<Value, GridError> {
        let line = span.start.line();
        match event {
            Event::Scalar(text, style, anchor, _tag) => {
                let v = Value::Scalar(Scalar { text: text.into_owned(), plain: style == ScalarStyle::Plain, line });
                self.remember(anchor, &v);
                Ok(v)
            }
            Event::Alias(id) => Ok(self.alias(id)),
            Event::SequenceStart(anchor, _tag) => {
                self.enter(line)?;
                let mut items = Vec::new();
                let mut nested = false;
                loop {
                    let (event, span) = self.next()?;
                    match event {
                        Event::SequenceEnd => break,
                        Event::Scalar(text, style, item_anchor, _tag) => {
                            let s = Scalar {
                                text: text.into_owned(),
                                plain: style == ScalarStyle::Plain,
                                line: span.start.line(),
                            };
                            self.remember(item_anchor, &Value::Scalar(s.clone()));
                            items.push(s);
                        }
                        Event::Alias(id) => match self.alias(id) {
                            Value::Scalar(s) => items.push(s),
                            _ => nested = true,
                        },
                        Event::SequenceStart(..) | Event::MappingStart(..) => {
                            self.enter(span.start.line())?;
                            self.skip_rest()?;
                            nested = true;
                        }
                        _ => return Err(GridError::parse(self.file, span.start.line(), "expected YAML: a list item")),
                    }
                }
                self.depth -= 1;
                let v = if nested { Value::Other("a nested list") } else { Value::List(items) };
                self.remember(anchor, &v);
                Ok(v)
            }
            Event::MappingStart(anchor, _tag) => {
                self.enter(line)?;
                self.skip_rest()?;
                let v = Value::Other("a mapping");
                self.remember(anchor, &v);
                Ok(v)
            }
            _ => Err(GridError::parse(self.file, line, "expected YAML: a value")),
        }
    }
}

/// The `key: value` pairs of the first document's top-level mapping, in order. Keys that
/// are not scalars (`? [a, b]: c`) are skipped, as no `map_server` key is one.
///
/// # Errors
/// [`GridError::Parse`] naming the file and line: malformed YAML (the parser's message), a
/// document that is not a mapping, nesting past [`MAX_YAML_DEPTH`].
pub(crate) fn top_level(text: &str, file: &Path) -> Result<Vec<Entry>, GridError> {
    let mut r = Reader { parser: Parser::new_from_str(text), file, depth: 0, anchors: HashMap::new() };
    let expected = "expected a YAML mapping of `key: value` pairs";
    loop {
        let (event, span) = r.next()?;
        match event {
            Event::StreamStart => {}
            Event::DocumentStart(_) => break,
            Event::StreamEnd => return Err(GridError::parse(file, 0, format!("{expected}, found an empty file"))),
            _ => return Err(GridError::parse(file, span.start.line(), format!("{expected}, found no document"))),
        }
    }
    let (event, span) = r.next()?;
    let line = span.start.line();
    match event {
        Event::MappingStart(..) => r.enter(line)?,
        Event::Scalar(text, style, ..) => {
            let s = Scalar { text: text.into_owned(), plain: style == ScalarStyle::Plain, line };
            let found =
                if s.is_null() { "an empty document".to_owned() } else { format!("the scalar {}", quote(&s.text)) };
            return Err(GridError::parse(file, line, format!("{expected}, found {found}")));
        }
        Event::SequenceStart(..) => return Err(GridError::parse(file, line, format!("{expected}, found a list"))),
        _ => return Err(GridError::parse(file, line, format!("{expected}, found an alias"))),
    }
    let mut entries = Vec::new();
    loop {
        let (event, span) = r.next()?;
        let line = span.start.line();
        let key = match event {
            Event::MappingEnd => break,
            Event::Scalar(text, ..) => Some(text.into_owned()),
            Event::Alias(id) => match r.alias(id) {
                Value::Scalar(s) => Some(s.text),
                _ => None,
            },
            Event::SequenceStart(..) | Event::MappingStart(..) => {
                r.enter(line)?;
                r.skip_rest()?;
                None
            }
            _ => return Err(GridError::parse(file, line, "expected YAML: a mapping key")),
        };
        let (event, span) = r.next()?;
        let value = r.value(event, span)?;
        if let Some(key) = key {
            entries.push(Entry { key, line, value });
        }
    }
    Ok(entries)
}

/// `text` as a YAML double-quoted scalar, so that any string reads back unchanged.
pub(crate) fn double_quoted(text: &str) -> String {
    let mut out = String::with_capacity(text.len() + 2);
    out.push('"');
    for c in text.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            '\t' => out.push_str("\\t"),
            '\r' => out.push_str("\\r"),
            c if c < ' '
                || ('\u{7f}'..='\u{9f}').contains(&c)
                || matches!(c, '\u{2028}' | '\u{2029}' | '\u{feff}' | '\u{fffe}' | '\u{ffff}') =>
            {
                out.push_str(&format!("\\u{:04X}", u32::from(c)));
            }
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn entries(text: &str) -> Vec<(String, usize, Value)> {
        top_level(text, Path::new("t.yaml")).unwrap().into_iter().map(|e| (e.key, e.line, e.value)).collect()
    }

    fn scalar(text: &str, line: usize) -> Value {
        Value::Scalar(Scalar { text: text.into(), plain: true, line })
    }

    #[test]
    fn block_flow_and_aliases_keep_lines() {
        let e = entries("%YAML 1.2\n---\na: &x 1\nb:\n  - 2\n  - 3\nc: {d: [4]}\ne: *x\n...\n--- [not read]\n");
        assert_eq!(e[0], ("a".into(), 3, scalar("1", 3)));
        assert_eq!(
            e[1],
            (
                "b".into(),
                4,
                Value::List(vec![
                    Scalar { text: "2".into(), plain: true, line: 5 },
                    Scalar { text: "3".into(), plain: true, line: 6 },
                ])
            )
        );
        assert_eq!(e[2].2, Value::Other("a mapping"));
        assert_eq!(e[3], ("e".into(), 8, scalar("1", 3)));
    }

    #[test]
    fn deep_nesting_is_refused_without_recursion() {
        for open in ["[", "{a: "] {
            let text = format!("k: {}", open.repeat(100_000));
            let err = top_level(&text, Path::new("deep.yaml")).unwrap_err().to_string();
            // Refused by this reader's depth limit or by the parser's own recursion limit.
            assert!(err.starts_with("deep.yaml:1: expected YAML"), "{err}");
        }
        let text = format!("{}1", "- ".repeat(100_000));
        let err = top_level(&text, Path::new("deep.yaml")).unwrap_err().to_string();
        assert!(err.starts_with("deep.yaml:1: expected a YAML mapping"), "{err}");
    }

    #[test]
    fn double_quoted_round_trips() {
        for s in ["plain", "a \"b\" \\ c", "tab\tnew\nline\r", "\u{1}\u{85}\u{feff}é", "- [x]: #y", ""] {
            let text = format!("k: {}\n", double_quoted(s));
            let e = entries(&text);
            assert_eq!(e[0].2, Value::Scalar(Scalar { text: s.into(), plain: false, line: 1 }), "{text}");
        }
    }
}
