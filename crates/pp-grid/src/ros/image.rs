//! Map images of every kind `map_server` reads from ROS users' maps: PGM (see
//! [`super::parse_pgm`]) and PNG, grey, grey + alpha, RGB or RGBA, 8 or 16 bits per sample
//! (palette and 1-, 2- and 4-bit images are expanded to 8 bits, a `tRNS` chunk to alpha).

use std::path::Path;

use crate::{GridError, GridLimits};

use super::{Pgm, parse_pgm};

/// The channels of a [`MapImage`]'s pixels, in their order in [`MapImage::samples`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ImageChannels {
    /// One grey sample.
    Grey,
    /// Grey, then alpha (the maximum sample value is opaque).
    GreyAlpha,
    /// Red, green, blue.
    Rgb,
    /// Red, green, blue, alpha.
    Rgba,
}

impl ImageChannels {
    /// Samples per pixel.
    ///
    /// ```
    /// assert_eq!(pp_grid::ros::ImageChannels::Rgba.count(), 4);
    /// ```
    #[must_use]
    pub fn count(self) -> usize {
        match self {
            ImageChannels::Grey => 1,
            ImageChannels::GreyAlpha => 2,
            ImageChannels::Rgb => 3,
            ImageChannels::Rgba => 4,
        }
    }

    /// Whether the last sample of a pixel is its alpha.
    ///
    /// ```
    /// assert!(pp_grid::ros::ImageChannels::GreyAlpha.has_alpha());
    /// assert!(!pp_grid::ros::ImageChannels::Rgb.has_alpha());
    /// ```
    #[must_use]
    pub fn has_alpha(self) -> bool {
        matches!(self, ImageChannels::GreyAlpha | ImageChannels::Rgba)
    }
}

/// A decoded map image: PGM or PNG.
///
/// ```
/// use pp_grid::ros::{ImageChannels, MapImage, Pgm};
/// let img = MapImage::from(Pgm { width: 2, height: 1, maxval: 255, samples: vec![0, 254] });
/// assert_eq!((img.channels, img.pixel(1)), (ImageChannels::Grey, &[254][..]));
/// ```
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct MapImage {
    /// Columns.
    pub width: u32,
    /// Rows; row 0 is the top.
    pub height: u32,
    /// What each pixel's samples are.
    pub channels: ImageChannels,
    /// Largest sample value (white, or opaque): a PGM's `maxval`, 255 or 65535 for PNG.
    pub maxval: u16,
    /// Samples, row-major from the top-left, [`ImageChannels::count`] per pixel.
    pub samples: Vec<u16>,
}

impl MapImage {
    /// The samples of pixel `i` (row-major index).
    ///
    /// # Panics
    /// When `i` is not a pixel of the image.
    #[must_use]
    pub fn pixel(&self, i: usize) -> &[u16] {
        let k = self.channels.count();
        &self.samples[i * k..(i + 1) * k]
    }
}

impl From<Pgm> for MapImage {
    fn from(pgm: Pgm) -> MapImage {
        MapImage {
            width: pgm.width,
            height: pgm.height,
            channels: ImageChannels::Grey,
            maxval: pgm.maxval,
            samples: pgm.samples,
        }
    }
}

/// The eight bytes every PNG file starts with.
pub const PNG_SIGNATURE: [u8; 8] = [0x89, b'P', b'N', b'G', b'\r', b'\n', 0x1a, b'\n'];

/// Parses a PNG image; `file` names it in errors. The header's size is checked against
/// `limits` before any pixel is allocated, and the decoder may allocate at most what an
/// image of `limits.max_cells` 16-bit RGBA pixels needs.
///
/// # Errors
/// [`GridError::LimitExceeded`] for an image past `limits.max_cells`;
/// [`GridError::ZeroSize`] for a zero width or height; [`GridError::Parse`] (line 0) for a
/// file that is not a PNG or is corrupt, with the decoder's reason.
///
/// ```
/// use pp_grid::ros::{parse_png, write_png, ImageChannels, MapImage};
/// use pp_grid::GridLimits;
/// let img = MapImage { width: 2, height: 1, channels: ImageChannels::Rgba, maxval: 255, samples: vec![0, 0, 0, 255, 255, 255, 255, 0] };
/// assert_eq!(parse_png(&write_png(&img).unwrap(), "a.png", GridLimits::DEFAULT).unwrap(), img);
/// let e = parse_png(b"not a png", "b.png", GridLimits::DEFAULT).unwrap_err();
/// assert!(e.to_string().starts_with("b.png:0: expected a PNG image"), "{e}");
/// ```
pub fn parse_png(bytes: &[u8], file: impl AsRef<Path>, limits: GridLimits) -> Result<MapImage, GridError> {
    let file = file.as_ref();
    let corrupt = |e: png::DecodingError| GridError::parse(file, 0, format!("expected a PNG image: {e}"));
    if !bytes.starts_with(&PNG_SIGNATURE) {
        return Err(GridError::parse(file, 0, "expected a PNG image: the file does not start with the PNG signature"));
    }
    let cap = usize::try_from(limits.max_cells.saturating_mul(8).saturating_add(1 << 20)).unwrap_or(usize::MAX);
    let mut decoder = png::Decoder::new_with_limits(std::io::Cursor::new(bytes), png::Limits { bytes: cap });
    decoder.set_transformations(png::Transformations::EXPAND);
    let header = decoder.read_header_info().map_err(corrupt)?;
    let (width, height) = (header.width, header.height);
    // Checked before the decoder allocates its output.
    limits.check_in_file(&[u64::from(width), u64::from(height)], file, 0)?;
    let mut reader = decoder.read_info().map_err(corrupt)?;
    let (color, depth) = reader.output_color_type();
    let channels = match color {
        png::ColorType::Grayscale => ImageChannels::Grey,
        png::ColorType::GrayscaleAlpha => ImageChannels::GreyAlpha,
        png::ColorType::Rgb => ImageChannels::Rgb,
        png::ColorType::Rgba => ImageChannels::Rgba,
        png::ColorType::Indexed => {
            return Err(GridError::parse(file, 0, "expected a PNG image: a palette image that was not expanded"));
        }
    };
    let mut buf = vec![0; reader.output_buffer_size()];
    let frame = reader.next_frame(&mut buf).map_err(corrupt)?;
    buf.truncate(frame.buffer_size());
    let n = width as usize * height as usize * channels.count();
    let (maxval, samples): (u16, Vec<u16>) = match depth {
        png::BitDepth::Sixteen => (65535, buf.chunks_exact(2).map(|c| u16::from_be_bytes([c[0], c[1]])).collect()),
        png::BitDepth::Eight => (255, buf.iter().map(|&b| u16::from(b)).collect()),
        other => {
            return Err(GridError::parse(
                file,
                0,
                format!("expected a PNG image: {other:?} samples were not expanded"),
            ));
        }
    };
    if samples.len() != n {
        return Err(GridError::parse(
            file,
            0,
            format!("expected a PNG image of {n} samples, decoded {}", samples.len()),
        ));
    }
    Ok(MapImage { width, height, channels, maxval, samples })
}

/// Parses a PNG (by its signature) or else a PGM image; `file` names it in errors.
///
/// # Errors
/// As [`parse_png`] or [`parse_pgm`].
///
/// ```
/// use pp_grid::ros::{parse_image, ImageChannels};
/// use pp_grid::GridLimits;
/// let img = parse_image(b"P2\n2 1\n255\n0 254\n", "m.pgm", GridLimits::DEFAULT).unwrap();
/// assert_eq!((img.channels, img.samples), (ImageChannels::Grey, vec![0, 254]));
/// ```
pub fn parse_image(bytes: &[u8], file: impl AsRef<Path>, limits: GridLimits) -> Result<MapImage, GridError> {
    if bytes.starts_with(&PNG_SIGNATURE) {
        parse_png(bytes, file, limits)
    } else {
        parse_pgm(bytes, file, limits).map(MapImage::from)
    }
}

/// Encodes an image as PNG, 8-bit when `maxval` is 255, 16-bit when it is 65535.
///
/// # Errors
/// [`GridError::BadParameter`] for another `maxval` or a sample count that is not
/// width × height × channels.
///
/// ```
/// use pp_grid::ros::{write_png, ImageChannels, MapImage};
/// let img = MapImage { width: 1, height: 1, channels: ImageChannels::Grey, maxval: 1000, samples: vec![7] };
/// assert!(write_png(&img).is_err());
/// ```
pub fn write_png(image: &MapImage) -> Result<Vec<u8>, GridError> {
    let depth = match image.maxval {
        255 => png::BitDepth::Eight,
        65535 => png::BitDepth::Sixteen,
        other => {
            return Err(GridError::BadParameter {
                name: "image.maxval",
                value: f64::from(other),
                expected: "255 (8-bit) or 65535 (16-bit) for PNG",
            });
        }
    };
    if image.samples.len() != image.width as usize * image.height as usize * image.channels.count() {
        return Err(GridError::BadParameter {
            name: "image.samples",
            value: image.samples.len() as f64,
            expected: "width × height × channels samples",
        });
    }
    let color = match image.channels {
        ImageChannels::Grey => png::ColorType::Grayscale,
        ImageChannels::GreyAlpha => png::ColorType::GrayscaleAlpha,
        ImageChannels::Rgb => png::ColorType::Rgb,
        ImageChannels::Rgba => png::ColorType::Rgba,
    };
    let data: Vec<u8> = if depth == png::BitDepth::Eight {
        image.samples.iter().map(|&s| s as u8).collect()
    } else {
        image.samples.iter().flat_map(|s| s.to_be_bytes()).collect()
    };
    let mut out = Vec::new();
    let encode = |e: png::EncodingError| GridError::BadParameter {
        name: "image",
        value: f64::NAN,
        expected: if matches!(e, png::EncodingError::LimitsExceeded) {
            "a size PNG can hold"
        } else {
            "an encodable image"
        },
    };
    let mut encoder = png::Encoder::new(&mut out, image.width, image.height);
    encoder.set_color(color);
    encoder.set_depth(depth);
    let mut writer = encoder.write_header().map_err(encode)?;
    writer.write_image_data(&data).map_err(encode)?;
    writer.finish().map_err(encode)?;
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_png_kind_round_trips() {
        for channels in [ImageChannels::Grey, ImageChannels::GreyAlpha, ImageChannels::Rgb, ImageChannels::Rgba] {
            for maxval in [255, 65535] {
                let n = 3 * 2 * channels.count();
                let samples = (0..n).map(|i| (i as u16 * 37) % maxval).collect();
                let img = MapImage { width: 3, height: 2, channels, maxval, samples };
                let back = parse_image(&write_png(&img).unwrap(), "r.png", GridLimits::DEFAULT).unwrap();
                assert_eq!(back, img, "{channels:?} {maxval}");
            }
        }
    }

    /// A tiny file whose header claims 100 000 × 100 000 pixels is refused from the header.
    #[test]
    fn huge_png_refused_before_allocation() {
        let img = MapImage { width: 1, height: 1, channels: ImageChannels::Grey, maxval: 255, samples: vec![0] };
        let mut bytes = write_png(&img).unwrap();
        // IHDR: signature (8), length (4), "IHDR" (4), then width and height; fix the CRC.
        bytes[16..20].copy_from_slice(&100_000u32.to_be_bytes());
        bytes[20..24].copy_from_slice(&100_000u32.to_be_bytes());
        let crc = crc32(&bytes[12..29]);
        bytes[29..33].copy_from_slice(&crc.to_be_bytes());
        let e = parse_png(&bytes, "big.png", GridLimits::DEFAULT).unwrap_err();
        assert_eq!(
            e.to_string(),
            "big.png: a 100000×100000 grid has 10000000000 cells, above the limit of 134217728 (GridLimits::max_cells)"
        );
        // A truncated file is a typed error, not a panic.
        let e = parse_png(&write_png(&img).unwrap()[..40], "cut.png", GridLimits::DEFAULT).unwrap_err();
        assert!(e.to_string().starts_with("cut.png:0: expected a PNG image"), "{e}");
    }

    fn crc32(bytes: &[u8]) -> u32 {
        let mut crc = !0u32;
        for &b in bytes {
            crc ^= u32::from(b);
            for _ in 0..8 {
                crc = if crc & 1 == 1 { (crc >> 1) ^ 0xEDB8_8320 } else { crc >> 1 };
            }
        }
        !crc
    }
}
