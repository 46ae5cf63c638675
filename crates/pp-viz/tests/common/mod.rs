//! Helpers shared by the integration tests: an independent GIF compositor.

#![allow(dead_code)]

/// Decodes a GIF into fully composited RGBA frames (disposal "keep", as pp-viz writes them),
/// plus the logical screen size.
pub fn composite_frames(bytes: &[u8]) -> (u16, u16, Vec<Vec<[u8; 4]>>, Vec<u16>) {
    let mut opts = gif::DecodeOptions::new();
    opts.set_color_output(gif::ColorOutput::RGBA);
    let mut dec = opts.read_info(bytes).expect("GIF header decodes");
    let (w, h) = (dec.width(), dec.height());
    let mut canvas = vec![[0u8; 4]; usize::from(w) * usize::from(h)];
    let mut frames = Vec::new();
    let mut delays = Vec::new();
    while let Some(frame) = dec.read_next_frame().expect("frame decodes") {
        for y in 0..usize::from(frame.height) {
            for x in 0..usize::from(frame.width) {
                let src = (y * usize::from(frame.width) + x) * 4;
                let px = &frame.buffer[src..src + 4];
                if px[3] != 0 {
                    let dst = (y + usize::from(frame.top)) * usize::from(w) + x + usize::from(frame.left);
                    canvas[dst] = [px[0], px[1], px[2], px[3]];
                }
            }
        }
        frames.push(canvas.clone());
        delays.push(frame.delay);
    }
    (w, h, frames, delays)
}

/// A palette colour as opaque RGBA.
pub fn rgb(c: (u8, u8, u8)) -> [u8; 4] {
    [c.0, c.1, c.2, 255]
}

/// The closed loops of an SVG path `d` written as `M x y` followed by relative `h`/`v` runs
/// and `z` (the form pp-viz uses for cell regions), as lists of integer vertices.
pub fn loops_of_path(d: &str) -> Vec<Vec<(i64, i64)>> {
    let mut loops = Vec::new();
    let mut chars = d.chars().peekable();
    let mut current: Vec<(i64, i64)> = Vec::new();
    let number = |chars: &mut std::iter::Peekable<std::str::Chars>| -> i64 {
        while chars.peek() == Some(&' ') {
            chars.next();
        }
        let mut s = String::new();
        while let Some(&c) = chars.peek() {
            if c == '-' && s.is_empty() || c.is_ascii_digit() {
                s.push(c);
                chars.next();
            } else {
                break;
            }
        }
        s.parse().unwrap_or_else(|_| panic!("number expected in {d:?}"))
    };
    while let Some(c) = chars.next() {
        match c {
            'M' => {
                let x = number(&mut chars);
                let y = number(&mut chars);
                current = vec![(x, y)];
            }
            'h' | 'v' => {
                let n = number(&mut chars);
                let &(x, y) = current.last().expect("run after M");
                current.push(if c == 'h' { (x + n, y) } else { (x, y + n) });
            }
            'z' => loops.push(std::mem::take(&mut current)),
            other => panic!("unexpected {other:?} in {d:?}"),
        }
    }
    assert!(current.is_empty(), "unclosed loop in {d:?}");
    loops
}

/// Cells whose centre lies inside the loops under the even-odd rule (a ray to +x crosses
/// an odd number of loop edges). The closing edge back to the first vertex counts; every
/// edge must be axis-parallel.
pub fn cells_inside(loops: &[Vec<(i64, i64)>], width: u32, height: u32) -> Vec<bool> {
    let mut inside = vec![false; (width * height) as usize];
    for lp in loops {
        for (i, &a) in lp.iter().enumerate() {
            let b = lp[(i + 1) % lp.len()];
            assert!(a.0 == b.0 || a.1 == b.1, "diagonal edge {a:?}-{b:?}");
            if a.0 != b.0 {
                continue;
            }
            // A vertical edge at x = a.0 spanning rows min..max: flips every cell left of it.
            let (y0, y1) = (a.1.min(b.1), a.1.max(b.1));
            for y in y0.max(0)..y1.min(i64::from(height)) {
                for x in 0..a.0.min(i64::from(width)) {
                    let cell = &mut inside[(y * i64::from(width) + x) as usize];
                    *cell = !*cell;
                }
            }
        }
    }
    inside
}

/// Number of 4-connected regions of `mask` (a plain flood fill).
pub fn count_regions(mask: &[bool], width: u32) -> usize {
    let w = width as usize;
    let mut seen = vec![false; mask.len()];
    let mut n = 0;
    for s in 0..mask.len() {
        if !mask[s] || seen[s] {
            continue;
        }
        n += 1;
        let mut stack = vec![s];
        seen[s] = true;
        while let Some(c) = stack.pop() {
            let mut next = vec![];
            if c % w > 0 {
                next.push(c - 1);
            }
            if c % w + 1 < w {
                next.push(c + 1);
            }
            if c >= w {
                next.push(c - w);
            }
            if c + w < mask.len() {
                next.push(c + w);
            }
            for m in next {
                if mask[m] && !seen[m] {
                    seen[m] = true;
                    stack.push(m);
                }
            }
        }
    }
    n
}
