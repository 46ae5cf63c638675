//! A self-contained `index.html` (no scripts, no external resources) made of sections with
//! text, tables, images and links. All text is escaped; every linked file name must be a plain
//! relative path inside the output directory, so the page works when the directory is moved.

use std::fmt::Write as _;
use std::path::{Component, Path, PathBuf};

use crate::error::{Result, VizError, write_file};
use crate::style::escape;

/// A table: a header row and body rows of plain strings (cells that look like numbers are
/// right-aligned). Rows may be shorter than the header; missing cells are left empty.
///
/// # Examples
/// ```
/// use pp_viz::Table;
/// let t = Table { header: vec!["algo".into(), "ms".into()], rows: vec![vec!["A*".into(), "1.5".into()]] };
/// assert_eq!(t.rows[0][1], "1.5");
/// ```
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Table {
    /// Column titles.
    pub header: Vec<String>,
    /// Body rows.
    pub rows: Vec<Vec<String>>,
}

/// An image shown inline (`<img>`, linked to the file itself), with a caption.
///
/// # Examples
/// ```
/// let img = pp_viz::Image { file: "pair0/astar.svg".into(), caption: "A*".into() };
/// assert!(img.file.ends_with(".svg"));
/// ```
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Image {
    /// File name relative to the output directory (`/`-separated, no `..`).
    pub file: String,
    /// Caption below the image (plain text).
    pub caption: String,
}

/// A plain link to a file in the output directory (for example `report.csv`).
///
/// # Examples
/// ```
/// let link = pp_viz::Link { file: "report.csv".into(), text: "CSV".into() };
/// assert_eq!(link.text, "CSV");
/// ```
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Link {
    /// File name relative to the output directory (`/`-separated, no `..`).
    pub file: String,
    /// Link text (plain text).
    pub text: String,
}

/// One section of the page: heading, paragraphs, links, tables, then images.
///
/// # Examples
/// ```
/// let s = pp_viz::Section { title: "Pair 0".into(), ..Default::default() };
/// assert!(s.images.is_empty());
/// ```
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Section {
    /// Heading (plain text).
    pub title: String,
    /// Paragraphs (plain text).
    pub paragraphs: Vec<String>,
    /// Links, shown as one line.
    pub links: Vec<Link>,
    /// Tables.
    pub tables: Vec<Table>,
    /// Images, shown in a wrapping row.
    pub images: Vec<Image>,
}

/// A whole page.
///
/// # Examples
/// ```
/// let page = pp_viz::Page { title: "Comparison".into(), sections: vec![] };
/// assert!(pp_viz::render_html(&page).unwrap().contains("<title>Comparison</title>"));
/// ```
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Page {
    /// Page title and top heading (plain text).
    pub title: String,
    /// Sections in order.
    pub sections: Vec<Section>,
}

/// Every file the page links to (images and links), in page order, without duplicates.
///
/// # Examples
/// ```
/// use pp_viz::{Image, Link, Page, Section, linked_files};
/// let page = Page {
///     title: "t".into(),
///     sections: vec![Section {
///         links: vec![Link { file: "report.md".into(), text: "report".into() }],
///         images: vec![Image { file: "a.svg".into(), caption: String::new() }],
///         ..Default::default()
///     }],
/// };
/// assert_eq!(linked_files(&page), vec!["report.md".to_string(), "a.svg".to_string()]);
/// ```
pub fn linked_files(page: &Page) -> Vec<String> {
    let mut files: Vec<String> = Vec::new();
    for section in &page.sections {
        let names = section.links.iter().map(|l| &l.file).chain(section.images.iter().map(|i| &i.file));
        for name in names {
            if !files.contains(name) {
                files.push(name.clone());
            }
        }
    }
    files
}

/// Checks that a link is a non-empty relative path with only normal components.
fn check_link(link: &str) -> Result<()> {
    let bad = || VizError::BadLink { link: link.to_string() };
    if link.is_empty() || link.contains('\\') || link.contains(':') || link.starts_with('/') {
        return Err(bad());
    }
    if !Path::new(link).components().all(|c| matches!(c, Component::Normal(_))) {
        return Err(bad());
    }
    Ok(())
}

/// Percent-encodes a relative file name for an `href`/`src` attribute (keeps `/`).
fn url(link: &str) -> String {
    let mut out = String::with_capacity(link.len());
    for b in link.bytes() {
        if b.is_ascii_alphanumeric() || matches!(b, b'-' | b'_' | b'.' | b'~' | b'/') {
            out.push(b as char);
        } else {
            let _ = write!(out, "%{b:02X}");
        }
    }
    out
}

fn looks_numeric(cell: &str) -> bool {
    let t = cell.trim().trim_end_matches('%').trim_end_matches('x');
    !t.is_empty() && t.parse::<f64>().is_ok()
}

fn anchor(i: usize) -> String {
    format!("s{i}")
}

/// Renders the page to HTML text.
///
/// # Errors
/// [`VizError::BadLink`] for a file name that is absolute, contains `..`, `\`, `:` or is empty.
///
/// # Examples
/// ```
/// use pp_viz::{Page, Section, Table, render_html};
/// let page = Page {
///     title: "A < B".into(),
///     sections: vec![Section {
///         title: "x".into(),
///         tables: vec![Table { header: vec!["a&b".into()], rows: vec![vec!["<script>".into()]] }],
///         ..Default::default()
///     }],
/// };
/// let html = render_html(&page).unwrap();
/// assert!(html.contains("A &lt; B") && html.contains("&lt;script&gt;") && !html.contains("<script>"));
/// ```
pub fn render_html(page: &Page) -> Result<String> {
    for file in linked_files(page) {
        check_link(&file)?;
    }
    let mut h = String::with_capacity(8192);
    let title = escape(&page.title);
    let _ = write!(
        h,
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>{title}</title>\n<style>\n\
body {{ font-family: sans-serif; margin: 1.5em; color: #222; }}\n\
table {{ border-collapse: collapse; margin: 0.6em 0; }}\n\
th, td {{ border: 1px solid #bbb; padding: 0.2em 0.6em; }}\n\
th {{ background: #eee; }}\n\
td.num {{ text-align: right; font-variant-numeric: tabular-nums; }}\n\
.images {{ display: flex; flex-wrap: wrap; gap: 1em; }}\n\
figure {{ margin: 0; }}\n\
figure img {{ max-width: 100%; border: 1px solid #ccc; image-rendering: pixelated; }}\n\
</style>\n</head>\n<body>\n<h1>{title}</h1>\n"
    );
    if page.sections.len() > 1 {
        h.push_str("<nav><ul>\n");
        for (i, section) in page.sections.iter().enumerate() {
            let _ = writeln!(h, "<li><a href=\"#{}\">{}</a></li>", anchor(i), escape(&section.title));
        }
        h.push_str("</ul></nav>\n");
    }
    for (i, section) in page.sections.iter().enumerate() {
        let _ = writeln!(h, "<section id=\"{}\">\n<h2>{}</h2>", anchor(i), escape(&section.title));
        for p in &section.paragraphs {
            let _ = writeln!(h, "<p>{}</p>", escape(p));
        }
        if !section.links.is_empty() {
            h.push_str("<p>");
            for (k, link) in section.links.iter().enumerate() {
                if k > 0 {
                    h.push_str(" · ");
                }
                let _ = write!(h, "<a href=\"{}\">{}</a>", escape(&url(&link.file)), escape(&link.text));
            }
            h.push_str("</p>\n");
        }
        for table in &section.tables {
            h.push_str("<table>\n");
            if !table.header.is_empty() {
                h.push_str("<thead><tr>");
                for cell in &table.header {
                    let _ = write!(h, "<th>{}</th>", escape(cell));
                }
                h.push_str("</tr></thead>\n");
            }
            h.push_str("<tbody>\n");
            let columns = table.rows.iter().map(Vec::len).chain([table.header.len()]).max().unwrap_or(0);
            for row in &table.rows {
                h.push_str("<tr>");
                for c in 0..columns {
                    let cell = row.get(c).map_or("", String::as_str);
                    let class = if looks_numeric(cell) { " class=\"num\"" } else { "" };
                    let _ = write!(h, "<td{class}>{}</td>", escape(cell));
                }
                h.push_str("</tr>\n");
            }
            h.push_str("</tbody>\n</table>\n");
        }
        if !section.images.is_empty() {
            h.push_str("<div class=\"images\">\n");
            for image in &section.images {
                let src = escape(&url(&image.file));
                let caption = escape(&image.caption);
                let _ = writeln!(
                    h,
                    "<figure><a href=\"{src}\"><img src=\"{src}\" alt=\"{caption}\" loading=\"lazy\"></a><figcaption>{caption}</figcaption></figure>"
                );
            }
            h.push_str("</div>\n");
        }
        h.push_str("</section>\n");
    }
    h.push_str("</body>\n</html>\n");
    Ok(h)
}

/// Writes `out_dir/index.html` and returns its path. Does not check that linked files exist
/// (write them before or after); use [`linked_files`] for that.
///
/// # Errors
/// As [`render_html`], plus [`VizError::Io`] naming the file.
///
/// # Examples
/// ```
/// use pp_viz::{Page, write_index};
/// let dir = std::env::temp_dir().join("pp_viz_doc_write_index");
/// std::fs::create_dir_all(&dir).unwrap();
/// let file = write_index(&dir, &Page { title: "t".into(), sections: vec![] }).unwrap();
/// assert_eq!(file, dir.join("index.html"));
/// assert!(file.exists());
/// ```
pub fn write_index(out_dir: &Path, page: &Page) -> Result<PathBuf> {
    let html = render_html(page)?;
    let path = out_dir.join("index.html");
    write_file(&path, html.as_bytes())?;
    Ok(path)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn links_are_checked() {
        for bad in ["", "/etc/passwd", "../x.svg", "a/../../b", "c:\\x", "http://x/y.png", "a\\b", "./x.png"] {
            assert!(check_link(bad).is_err(), "{bad:?} accepted");
        }
        for good in ["a.svg", "pair 0/a+b.gif", "dir/sub/x.png"] {
            assert!(check_link(good).is_ok(), "{good:?} rejected");
        }
    }

    #[test]
    fn url_encodes_unsafe_bytes() {
        assert_eq!(url("pair 0/a+b&c.svg"), "pair%200/a%2Bb%26c.svg");
        assert_eq!(url("ü.png"), "%C3%BC.png");
    }

    #[test]
    fn numeric_detection() {
        assert!(looks_numeric("1.5") && looks_numeric(" 12 ") && looks_numeric("1.02x") && looks_numeric("50%"));
        assert!(!looks_numeric("A*") && !looks_numeric("") && !looks_numeric("yes"));
    }
}
