//! Lines of keys in a scenario's TOML text, read from the TOML parser's spans, so that an
//! error names the line of the value that is wrong.

use toml::Spanned;
use toml::de::{DeTable, DeValue};

/// One step of a path into the TOML document: a key of a table or an element of an array
/// (`[[query]]` tables are the elements of the array `query`).
#[derive(Debug, Clone, Copy)]
pub(crate) enum Step<'a> {
    /// A key of a table.
    Key(&'a str),
    /// An element of an array.
    Index(usize),
}

/// The parsed document with its spans, for [`Locator::line`].
pub(crate) struct Locator<'t> {
    text: &'t str,
    root: Option<Spanned<DeTable<'t>>>,
}

/// Where a step led: a table (the root) or a value.
enum Node<'a, 't> {
    Table(&'a DeTable<'t>),
    Value(&'a DeValue<'t>),
}

impl<'t> Locator<'t> {
    /// Parses `text`; a text that does not parse locates nothing (every line is 0), since
    /// the deserialiser reports its syntax error with its own span first.
    pub(crate) fn new(text: &'t str) -> Self {
        Locator { text, root: DeTable::parse(text).ok() }
    }

    /// 1-based line of the deepest step of `path` that exists (the key itself for a key,
    /// the element's first token for an array element); 0 when the first step is absent.
    pub(crate) fn line(&self, path: &[Step<'_>]) -> usize {
        let Some(root) = &self.root else { return 0 };
        let mut node = Node::Table(root.get_ref());
        let mut offset = None;
        for step in path {
            let next: Option<(usize, &Spanned<DeValue<'t>>)> = match (step, &node) {
                (Step::Key(k), Node::Table(t)) => find(t, k),
                (Step::Key(k), Node::Value(DeValue::Table(t))) => find(t, k),
                (Step::Index(i), Node::Value(DeValue::Array(a))) => a.get(*i).map(|v| (v.span().start, v)),
                _ => None,
            };
            let Some((at, value)) = next else { break };
            offset = Some(at);
            node = Node::Value(value.get_ref());
        }
        offset.map_or(0, |o| line_of(self.text, o))
    }

    /// The line of `key` in top-level table `table` (`[robot]`, `[world]`), else of the
    /// table, else 0.
    pub(crate) fn key(&self, table: &str, key: &str) -> usize {
        self.line(&[Step::Key(table), Step::Key(key)])
    }

    /// The line of `key` in the `index`-th `[[query]]`, else of that query, else 0.
    pub(crate) fn query(&self, index: usize, key: &str) -> usize {
        self.line(&[Step::Key("query"), Step::Index(index), Step::Key(key)])
    }
}

fn find<'a, 't>(table: &'a DeTable<'t>, key: &str) -> Option<(usize, &'a Spanned<DeValue<'t>>)> {
    table.iter().find(|(k, _)| k.get_ref().as_ref() == key).map(|(k, v)| (k.span().start, v))
}

/// Converts a byte offset of a text into a 1-based line number.
pub(crate) fn line_of(text: &str, offset: usize) -> usize {
    1 + text.as_bytes()[..offset.min(text.len())].iter().filter(|&&b| b == b'\n').count()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lines_come_from_spans() {
        let text = "name = \"x\"\n[robot]\n\nradius = 0.2\n[[query]]\nstart = [1, 2]\ngoal = [3, 4]\n[[query]]\n# c\ngoal = [5, 6]\nstart = [7, 8]\n[params.rrt]\nstep = 1\n";
        let l = Locator::new(text);
        assert_eq!(l.key("robot", "radius"), 4);
        assert_eq!(l.key("robot", "links"), 2, "the table when the key is absent");
        assert_eq!(l.key("world", "bounds"), 0);
        assert_eq!(l.query(0, "goal"), 7);
        assert_eq!(l.query(1, "start"), 11);
        assert_eq!(l.line(&[Step::Key("params"), Step::Key("rrt"), Step::Key("step")]), 13);
        assert_eq!(Locator::new("[broken").key("robot", "radius"), 0);
    }
}
