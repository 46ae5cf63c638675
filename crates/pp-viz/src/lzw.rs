//! GIF LZW encoder specialised for 16-colour images (minimum code size 4).
//!
//! The `gif` crate's general encoder handles any palette; with at most 16 symbols a dense
//! `4096 x 16` child table makes every input byte one table lookup, and runs of one colour
//! skip ahead (see [`encode`]).
//! The code-size schedule follows the classic `gif.h` encoder: widen when the next free code
//! reaches `1 << width`, clear when code 4095 is assigned. Output is the byte layout
//! `gif::Encoder::write_lzw_pre_encoded_frame` expects: minimum code size, then the LZW bytes.

const MIN_CODE_SIZE: u32 = 4;
const CLEAR: u16 = 1 << MIN_CODE_SIZE;
const END: u16 = CLEAR + 1;
const ALPHABET: usize = 1 << MIN_CODE_SIZE;

struct BitWriter {
    out: Vec<u8>,
    acc: u64,
    n_bits: u32,
}

impl BitWriter {
    #[inline]
    fn put(&mut self, code: u16, width: u32) {
        self.acc |= u64::from(code) << self.n_bits;
        self.n_bits += width;
        while self.n_bits >= 8 {
            self.out.push(self.acc as u8);
            self.acc >>= 8;
            self.n_bits -= 8;
        }
    }

    fn finish(mut self) -> Vec<u8> {
        if self.n_bits > 0 {
            self.out.push(self.acc as u8);
        }
        self.out
    }
}

/// Encodes palette indices (each `< 16`; larger values are masked to 4 bits) into
/// `[min_code_size, lzw bytes...]`.
///
/// Runs of one colour (transparent areas of delta frames, cell blocks) take a shortcut:
/// the table is prefix-closed, so the longest entry matching a run `c^r` is `c^min(r, k)`
/// where `c^k` is the longest run of `c` in the table; `run_code` finds it directly instead
/// of walking the chain one byte at a time. The emitted codes are exactly those of the plain
/// algorithm.
pub(crate) fn encode(pixels: &[u8]) -> Vec<u8> {
    let mut w = BitWriter { out: Vec::with_capacity(pixels.len() / 8 + 16), acc: 0, n_bits: 0 };
    w.out.push(MIN_CODE_SIZE as u8);
    let mut width = MIN_CODE_SIZE + 1;
    w.put(CLEAR, width);
    if pixels.is_empty() {
        w.put(END, width);
        return w.finish();
    }
    // children[code * 16 + symbol] = code of the string `code + symbol`, 0 = absent.
    let mut children = vec![0u16; 4096 * ALPHABET];
    // run_len[code] = n if the code's string is n copies of symbol run_sym[code], else 0.
    let mut run_len = vec![0u16; 4096];
    let mut run_sym = vec![0u8; 4096];
    for (c, s) in run_sym.iter_mut().enumerate().take(ALPHABET) {
        *s = c as u8;
    }
    // run_code[symbol * 4096 + n] = code of the string of n copies of symbol; longest[symbol] = max n.
    let mut run_code = vec![0u16; ALPHABET * 4096];
    let mut longest = [1u16; ALPHABET];
    let reset = |run_len: &mut [u16], run_code: &mut [u16], longest: &mut [u16; ALPHABET]| {
        run_len.fill(0);
        for c in 0..ALPHABET {
            run_len[c] = 1;
            run_code[c * 4096 + 1] = c as u16;
        }
        *longest = [1; ALPHABET];
    };
    reset(&mut run_len, &mut run_code, &mut longest);
    let mut max_code = END;
    let n = pixels.len();
    // Start a string at position i: jump along the run of pixels[i] as far as the table allows.
    let start = |i: usize, run_code: &[u16], longest: &[u16; ALPHABET]| -> (u16, usize) {
        let sym = usize::from(pixels[i] & 0x0f);
        let limit = usize::from(longest[sym]).min(n - i);
        let mut r = 1;
        while r < limit && pixels[i + r] & 0x0f == sym as u8 {
            r += 1;
        }
        (run_code[sym * 4096 + r], i + r)
    };
    let (mut cur, mut i) = start(0, &run_code, &longest);
    while i < n {
        let sym = usize::from(pixels[i] & 0x0f);
        let slot = usize::from(cur) * ALPHABET + sym;
        let child = children[slot];
        if child != 0 {
            cur = child;
            i += 1;
            continue;
        }
        w.put(cur, width);
        max_code += 1;
        children[slot] = max_code;
        let cur_run = run_len[usize::from(cur)];
        if cur_run != 0 && usize::from(run_sym[usize::from(cur)]) == sym {
            // `cur` is a run of `sym`: the new string is one longer run of it.
            let len = cur_run + 1;
            run_len[usize::from(max_code)] = len;
            run_sym[usize::from(max_code)] = sym as u8;
            run_code[sym * 4096 + usize::from(len)] = max_code;
            longest[sym] = longest[sym].max(len);
        }
        if u32::from(max_code) >= (1 << width) {
            width += 1;
        }
        if max_code == 4095 {
            w.put(CLEAR, width);
            children.fill(0);
            reset(&mut run_len, &mut run_code, &mut longest);
            width = MIN_CODE_SIZE + 1;
            max_code = END;
        }
        (cur, i) = start(i, &run_code, &longest);
    }
    w.put(cur, width);
    w.put(END, width);
    w.finish()
}

/// The plain algorithm (one table step per pixel), kept as the oracle for [`encode`].
#[cfg(test)]
fn encode_plain(pixels: &[u8]) -> Vec<u8> {
    let mut w = BitWriter { out: Vec::with_capacity(pixels.len() / 8 + 16), acc: 0, n_bits: 0 };
    w.out.push(MIN_CODE_SIZE as u8);
    let mut width = MIN_CODE_SIZE + 1;
    w.put(CLEAR, width);
    let Some((&first, rest)) = pixels.split_first() else {
        w.put(END, width);
        return w.finish();
    };
    let mut children = vec![0u16; 4096 * ALPHABET];
    let mut max_code = END;
    let mut cur = u16::from(first & 0x0f);
    for &byte in rest {
        let sym = usize::from(byte & 0x0f);
        let slot = usize::from(cur) * ALPHABET + sym;
        let child = children[slot];
        if child != 0 {
            cur = child;
            continue;
        }
        w.put(cur, width);
        max_code += 1;
        children[slot] = max_code;
        if u32::from(max_code) >= (1 << width) {
            width += 1;
        }
        if max_code == 4095 {
            w.put(CLEAR, width);
            children.fill(0);
            width = MIN_CODE_SIZE + 1;
            max_code = END;
        }
        cur = sym as u16;
    }
    w.put(cur, width);
    w.put(END, width);
    w.finish()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Decodes through the `gif` crate (an independent decoder) and returns the pixels.
    fn roundtrip(pixels: &[u8], width: u16) -> Vec<u8> {
        assert!(encode(pixels) == encode_plain(pixels), "shortcut changed the code stream");
        let height = (pixels.len() / usize::from(width)) as u16;
        let mut bytes = Vec::new();
        {
            let palette: Vec<u8> = (0..48).collect();
            let mut enc = ::gif::Encoder::new(&mut bytes, width, height, &palette).unwrap();
            let mut frame = ::gif::Frame { width, height, ..Default::default() };
            frame.buffer = std::borrow::Cow::Owned(encode(pixels));
            enc.write_lzw_pre_encoded_frame(&frame).unwrap();
        }
        let mut opts = ::gif::DecodeOptions::new();
        opts.set_color_output(::gif::ColorOutput::Indexed);
        let mut dec = opts.read_info(&bytes[..]).unwrap();
        dec.read_next_frame().unwrap().unwrap().buffer.to_vec()
    }

    fn xorshift(state: &mut u64) -> u64 {
        *state ^= *state << 13;
        *state ^= *state >> 7;
        *state ^= *state << 17;
        *state
    }

    #[test]
    fn random_noise_roundtrips() {
        // Noise fills the table quickly, exercising every width change and many clears.
        let mut s = 0x9e3779b97f4a7c15;
        for len in [1usize, 2, 3, 17, 255, 4096, 100_000] {
            let pixels: Vec<u8> = (0..len).map(|_| (xorshift(&mut s) % 16) as u8).collect();
            let width = if len.is_multiple_of(100) { 100 } else { 1 };
            assert!(roundtrip(&pixels, width) == pixels, "len {len}");
        }
    }

    #[test]
    fn long_runs_roundtrip() {
        // Runs grow the strings to thousands of symbols (the usual case for maps).
        let mut pixels = vec![3u8; 250_000];
        pixels[1234..5678].fill(7);
        pixels[200_000..].fill(15);
        assert!(roundtrip(&pixels, 500) == pixels);
    }

    #[test]
    fn random_runs_roundtrip() {
        // Runs of random length and colour: the shortcut path across many table clears.
        let mut s = 7;
        let mut pixels = Vec::new();
        while pixels.len() < 300_000 {
            let sym = (xorshift(&mut s) % 16) as u8;
            let len = 1 + (xorshift(&mut s) % 700) as usize;
            pixels.extend(std::iter::repeat_n(sym, len));
        }
        pixels.truncate(300_000);
        assert!(roundtrip(&pixels, 600) == pixels);
    }

    #[test]
    fn few_symbols_roundtrip() {
        let mut s = 42;
        let pixels: Vec<u8> = (0..60_000).map(|_| if xorshift(&mut s).is_multiple_of(97) { 2 } else { 0 }).collect();
        assert!(roundtrip(&pixels, 300) == pixels);
    }
}
