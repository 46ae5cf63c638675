//! index.html: text is escaped, and every file the page links to exists after writing.

use std::collections::BTreeSet;

use pp_viz::*;

/// Every `src="..."` / `href="..."` value in the HTML, found by scanning the text (an
/// oracle independent of `linked_files`), with `%XX` decoded and in-page anchors skipped.
fn scanned_links(html: &str) -> BTreeSet<String> {
    let mut out = BTreeSet::new();
    for attr in ["src=\"", "href=\""] {
        for (i, _) in html.match_indices(attr) {
            let rest = &html[i + attr.len()..];
            let value = &rest[..rest.find('"').unwrap()];
            if value.starts_with('#') {
                continue;
            }
            let value = value.replace("&amp;", "&");
            let bytes = value.as_bytes();
            let mut decoded = Vec::new();
            let mut k = 0;
            while k < bytes.len() {
                if bytes[k] == b'%' {
                    decoded.push(u8::from_str_radix(&value[k + 1..k + 3], 16).unwrap());
                    k += 3;
                } else {
                    decoded.push(bytes[k]);
                    k += 1;
                }
            }
            out.insert(String::from_utf8(decoded).unwrap());
        }
    }
    out
}

#[test]
fn html_links_only_files_that_exist() {
    let dir = std::env::temp_dir().join(format!("pp_viz_test_html_{}", std::process::id()));
    let sub = dir.join("pair 0");
    std::fs::create_dir_all(&sub).unwrap();
    let scene = GridScene::from_ascii("...\n.#.\n...").unwrap();
    let overlay = Overlay { explored: vec![0, 1, 2], path: vec![(0.5, 0.5), (2.5, 2.5)], ..Overlay::default() };
    write_svg(&sub.join("a*.svg"), &scene.clone().into(), &overlay, &SvgOptions::default()).unwrap();
    save_bytes(&sub.join("a&b.gif"), &exploration_gif(&scene, &overlay, &GifOptions::default()).unwrap()).unwrap();
    write_line_chart_svg(&dir.join("sweep.svg"), &[Series::from_xy("A*", &[(1.0, 1.0)])], &PlotOptions::default())
        .unwrap();
    std::fs::write(dir.join("report.csv"), "a,b\n").unwrap();
    let page = Page {
        title: "Compare <all>".into(),
        sections: vec![
            Section {
                title: "Summary".into(),
                paragraphs: vec!["Times in ms & nodes".into()],
                links: vec![Link { file: "report.csv".into(), text: "CSV".into() }],
                tables: vec![Table {
                    header: vec!["algorithm".into(), "time (ms)".into()],
                    rows: vec![vec!["A*".into(), "1.25".into()], vec!["<b>bold</b>".into()]],
                }],
                images: vec![Image { file: "sweep.svg".into(), caption: "sweep".into() }],
            },
            Section {
                title: "Pair 0".into(),
                images: vec![
                    Image { file: "pair 0/a*.svg".into(), caption: "A* \"final\"".into() },
                    Image { file: "pair 0/a&b.gif".into(), caption: "animation".into() },
                ],
                ..Section::default()
            },
        ],
    };
    let index = write_index(&dir, &page).unwrap();
    let html = std::fs::read_to_string(&index).unwrap();
    let links = scanned_links(&html);
    assert_eq!(links, linked_files(&page).into_iter().collect::<BTreeSet<_>>());
    assert_eq!(links.len(), 4);
    for file in &links {
        assert!(dir.join(file).is_file(), "{file} linked but missing");
    }
    assert!(html.contains("Compare &lt;all&gt;") && html.contains("&lt;b&gt;bold&lt;/b&gt;"));
    assert!(html.contains("A* &quot;final&quot;"));
    assert!(html.contains("<td class=\"num\">1.25</td>"));
    // The short row is padded to the header width.
    assert!(html.contains("<tr><td>&lt;b&gt;bold&lt;/b&gt;</td><td></td></tr>"));
    assert!(html.contains("href=\"#s1\""));
}

#[test]
fn links_outside_the_out_dir_are_rejected() {
    for bad in ["../secret.svg", "/etc/passwd", "", "http://example.com/x.png", "a\\b.svg"] {
        let page = Page {
            title: "t".into(),
            sections: vec![Section {
                images: vec![Image { file: bad.into(), caption: String::new() }],
                ..Section::default()
            }],
        };
        assert!(matches!(render_html(&page), Err(VizError::BadLink { link }) if link == bad));
    }
    let missing = std::path::Path::new("/nonexistent-dir");
    assert!(matches!(write_index(missing, &Page::default()), Err(VizError::Io { .. })));
}
