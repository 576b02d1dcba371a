//! PNG output of images (8 bits per channel).

use std::fs::File;
use std::io::BufWriter;
use std::path::Path;

use png::{BitDepth, ColorType, Encoder, EncodingError};

use crate::error::Num;
use crate::{Error, Result};

/// 8-bit grayscale PNG of a width×height f32 image (row 0 = top row of the
/// file), mapping [lo, hi] linearly to 0..255 with clamping.
pub fn write_gray(
    path: &Path,
    width: usize,
    height: usize,
    pixels: &[f32],
    lo: f32,
    hi: f32,
) -> Result<()> {
    check_size(width, height, 1, pixels.len())?;
    if !(lo.is_finite() && hi.is_finite() && lo < hi) {
        return Err(Error::invalid(format!(
            "gray range [{}, {}] must be finite with lo < hi",
            Num(lo),
            Num(hi)
        )));
    }
    if let Some(i) = pixels.iter().position(|p| p.is_nan()) {
        return Err(Error::invalid(format!("pixel {i} is NaN")));
    }
    let scale = 255.0 / (hi as f64 - lo as f64);
    let bytes: Vec<u8> = pixels
        .iter()
        .map(|&p| ((p as f64 - lo as f64) * scale).clamp(0.0, 255.0).round() as u8)
        .collect();
    encode(path, width, height, ColorType::Grayscale, &bytes)
}

/// 8-bit RGB or RGBA PNG (channels 3 or 4), pixels row-major.
pub fn write_rgb8(
    path: &Path,
    width: usize,
    height: usize,
    channels: usize,
    pixels: &[u8],
) -> Result<()> {
    let color = match channels {
        3 => ColorType::Rgb,
        4 => ColorType::Rgba,
        _ => {
            return Err(Error::invalid(format!(
                "PNG images have 3 or 4 channels here, got {channels}"
            )))
        }
    };
    check_size(width, height, channels, pixels.len())?;
    encode(path, width, height, color, pixels)
}

/// Checks that the image is non-empty, fits PNG's 32-bit sizes and that
/// `len` is width·height·channels.
fn check_size(width: usize, height: usize, channels: usize, len: usize) -> Result<()> {
    if width == 0 || height == 0 || u32::try_from(width).is_err() || u32::try_from(height).is_err()
    {
        return Err(Error::invalid(format!(
            "image size {width}x{height} must be 1 to 2^32-1 on each side"
        )));
    }
    let need = width
        .checked_mul(height)
        .and_then(|n| n.checked_mul(channels));
    if need != Some(len) {
        return Err(Error::invalid(format!(
            "a {width}x{height} image with {channels} channel(s) needs {} values, got {len}",
            need.map_or("too many".to_string(), |n| n.to_string())
        )));
    }
    Ok(())
}

fn encode(path: &Path, width: usize, height: usize, color: ColorType, data: &[u8]) -> Result<()> {
    let file = File::create(path).map_err(|e| Error::io_at(path, e))?;
    let mut encoder = Encoder::new(BufWriter::new(file), width as u32, height as u32);
    encoder.set_color(color);
    encoder.set_depth(BitDepth::Eight);
    let fail = |e: EncodingError| match e {
        EncodingError::IoError(e) => Error::io_at(path, e),
        e => Error::invalid(format!("{}: {e}", path.display())),
    };
    let mut writer = encoder.write_header().map_err(fail)?;
    writer.write_image_data(data).map_err(fail)?;
    writer.finish().map_err(fail)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::io::testutil::scratch;
    use crate::ErrorKind;

    fn decode(path: &Path) -> (png::OutputInfo, Vec<u8>) {
        let mut reader = png::Decoder::new(File::open(path).unwrap())
            .read_info()
            .unwrap();
        let mut buf = vec![0; reader.output_buffer_size()];
        let info = reader.next_frame(&mut buf).unwrap();
        buf.truncate(info.buffer_size());
        (info, buf)
    }

    #[test]
    fn gray_maps_range_with_clamping() {
        let p = scratch("png-gray").join("g.png");
        let pixels = [-1.0, 0.0, 0.5, 1.0, 2.0, f32::INFINITY];
        write_gray(&p, 3, 2, &pixels, 0.0, 1.0).unwrap();
        let (info, data) = decode(&p);
        assert_eq!(
            (info.width, info.height, info.color_type),
            (3, 2, ColorType::Grayscale)
        );
        assert_eq!(data, [0, 0, 128, 255, 255, 255]);
    }

    #[test]
    fn rgb_and_rgba_round_trip() {
        let dir = scratch("png-rgb");
        for channels in [3, 4] {
            let p = dir.join(format!("c{channels}.png"));
            let pixels: Vec<u8> = (0..2 * 2 * channels as u8).map(|v| v * 10).collect();
            write_rgb8(&p, 2, 2, channels, &pixels).unwrap();
            let (info, data) = decode(&p);
            assert_eq!(
                info.color_type,
                if channels == 3 {
                    ColorType::Rgb
                } else {
                    ColorType::Rgba
                }
            );
            assert_eq!(data, pixels);
        }
    }

    #[test]
    fn rejects_bad_arguments() {
        let dir = scratch("png-errors");
        let p = dir.join("x.png");
        let kind = |r: Result<()>| r.unwrap_err().kind;
        assert_eq!(
            kind(write_gray(&p, 0, 1, &[], 0.0, 1.0)),
            ErrorKind::InvalidArgument
        );
        assert_eq!(
            kind(write_gray(&p, 2, 1, &[0.0], 0.0, 1.0)),
            ErrorKind::InvalidArgument
        );
        assert_eq!(
            kind(write_gray(&p, 1, 1, &[0.0], 1.0, 1.0)),
            ErrorKind::InvalidArgument
        );
        assert_eq!(
            kind(write_gray(&p, 1, 1, &[f32::NAN], 0.0, 1.0)),
            ErrorKind::InvalidArgument
        );
        assert_eq!(
            kind(write_rgb8(&p, 1, 1, 2, &[0, 0])),
            ErrorKind::InvalidArgument
        );
        assert_eq!(
            kind(write_rgb8(&p, usize::MAX, 2, 3, &[])),
            ErrorKind::InvalidArgument
        );
        assert_eq!(
            kind(write_rgb8(&p, 1, 1, 3, &[0; 4])),
            ErrorKind::InvalidArgument
        );
        let e = write_rgb8(&dir.join("no/such/dir.png"), 1, 1, 3, &[0; 3]).unwrap_err();
        assert_eq!(e.kind, ErrorKind::Io);
        assert!(e.message.contains("dir.png"), "{}", e.message);
        assert!(!p.exists());
    }
}
