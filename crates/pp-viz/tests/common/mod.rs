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
