//! A plotters backend writing the SVG document that plotters' own `SVGBackend` (plotters-svg
//! 0.3.7) writes, byte for byte, into one buffer without `core::fmt`: small integers from a table,
//! colours from a table, an opacity or font size formatted once and reused while it repeats,
//! attribute values pushed whole when they need no escaping. plotters' backend formatted every
//! number with `format!` into a fresh `String` and escaped every value char by char: ~180 M
//! instructions of the ~800 M the paper case's figures cost (issue 17). `tests/svg_writer.rs`
//! compares the two on the figures' drawings.
//!
//! One change on top, which `SvgWriter::new` makes and `SvgWriter::plotters_document` leaves
//! out: consecutive opaque strokes of one colour and width (plotters' light mesh lines, its
//! axis ticks: ~11 500 elements of the paper case's ~14 000) are written as the subpaths of one
//! `<path>` instead of a `<line>` or `<polyline>` each. Painting opaque strokes of one colour
//! one after the other or as one path covers the same pixels; the tests check that the merged
//! document, split back into elements, is plotters' one.

use std::fmt::Write as _;
use std::path::Path;

use plotters_backend::text_anchor::{HPos, VPos};
use plotters_backend::{
    BackendColor, BackendCoord, BackendStyle, BackendTextStyle, DrawingBackend, DrawingErrorKind,
    FontStyle, FontTransform,
};

/// An f64 as `Display` prints it, kept while the same value comes again (opacities and font
/// sizes repeat over a figure's elements).
#[derive(Default)]
struct Repeated {
    bits: Option<u64>,
    text: String,
}

impl Repeated {
    fn get(&mut self, v: f64) -> &str {
        if self.bits != Some(v.to_bits()) {
            self.text.clear();
            write!(self.text, "{v}").ok();
            self.bits = Some(v.to_bits());
        }
        &self.text
    }
}

/// The SVG backend: the document grows in a caller's buffer and is written to `file` (if any)
/// by `present`.
pub struct SvgWriter<'a> {
    buf: &'a mut Vec<u8>,
    size: (u32, u32),
    file: Option<&'a Path>,
    /// The root element is open until `present`.
    open: bool,
    opacity: Repeated,
    font_size: Repeated,
    /// Whether opaque strokes are merged into paths (module docs).
    merge_strokes: bool,
    /// The colour and width of the `<path>` whose `d` is open, if one is.
    open_stroke: Option<((u8, u8, u8), u32)>,
    /// A polyline's points, while `draw_path` decides whether it merges.
    points: Vec<BackendCoord>,
}

impl<'a> SvgWriter<'a> {
    /// A document of `size` pixels in `buf` (cleared first), written to `file` by `present`;
    /// opaque strokes of one colour and width merged into paths (module docs).
    pub fn new(buf: &'a mut Vec<u8>, size: (u32, u32), file: Option<&'a Path>) -> Self {
        Self::with_merging(buf, size, file, true)
    }

    /// The document plotters' `SVGBackend` writes, byte for byte: no strokes merged.
    pub fn plotters_document(
        buf: &'a mut Vec<u8>,
        size: (u32, u32),
        file: Option<&'a Path>,
    ) -> Self {
        Self::with_merging(buf, size, file, false)
    }

    fn with_merging(
        buf: &'a mut Vec<u8>,
        size: (u32, u32),
        file: Option<&'a Path>,
        merge_strokes: bool,
    ) -> Self {
        buf.clear();
        let mut w = SvgWriter {
            buf,
            size,
            file,
            open: true,
            opacity: Repeated::default(),
            font_size: Repeated::default(),
            merge_strokes,
            open_stroke: None,
            points: Vec::new(),
        };
        w.buf.extend_from_slice(b"<svg width=\"");
        w.int(size.0 as i64);
        w.buf.extend_from_slice(b"\" height=\"");
        w.int(size.1 as i64);
        w.buf.extend_from_slice(b"\" viewBox=\"0 0 ");
        w.int(size.0 as i64);
        w.buf.push(b' ');
        w.int(size.1 as i64);
        w.buf
            .extend_from_slice(b"\" xmlns=\"http://www.w3.org/2000/svg\">\n");
        w
    }

    #[inline]
    fn int(&mut self, v: i64) {
        push_int(self.buf, v);
    }

    /// ` key="v"` for an integer.
    fn attr_int(&mut self, key: &str, v: i64) {
        self.buf.push(b' ');
        self.buf.extend_from_slice(key.as_bytes());
        self.buf.extend_from_slice(b"=\"");
        self.int(v);
        self.buf.push(b'"');
    }

    /// ` key="value"`, the value escaped as plotters does.
    fn attr(&mut self, key: &str, value: &str) {
        self.buf.push(b' ');
        self.buf.extend_from_slice(key.as_bytes());
        self.buf.extend_from_slice(b"=\"");
        escape_into(self.buf, value);
        self.buf.push(b'"');
    }

    fn opacity(&mut self, color: BackendColor) {
        let text = self.opacity.get(color.alpha);
        self.buf.extend_from_slice(b" opacity=\"");
        self.buf.extend_from_slice(text.as_bytes());
        self.buf.push(b'"');
    }

    fn color(&mut self, key: &str, color: BackendColor) {
        self.buf.push(b' ');
        self.buf.extend_from_slice(key.as_bytes());
        self.buf.extend_from_slice(b"=\"");
        push_hex(self.buf, color);
        self.buf.push(b'"');
    }

    /// Appends `points` as a subpath of the open `<path>` of opaque strokes of `color` and
    /// `width`, opening one (after closing another) if needed. Returns false, writing nothing,
    /// when the stroke is not merged: merging is off, the stroke is not opaque, or one of its
    /// segments is neither horizontal nor vertical (where opaque strokes of one colour cross
    /// at an angle, painting them one after the other blends the antialiased edge twice and
    /// one path blends it once: the 3D path's helix renders differently).
    fn merged_stroke(&mut self, color: BackendColor, width: u32, points: &[BackendCoord]) -> bool {
        let axis_aligned = points
            .windows(2)
            .all(|w| w[0].0 == w[1].0 || w[0].1 == w[1].1);
        if !self.merge_strokes || color.alpha != 1.0 || points.is_empty() || !axis_aligned {
            return false;
        }
        let key = (color.rgb, width);
        if self.open_stroke != Some(key) {
            self.close_stroke();
            self.buf.extend_from_slice(b"<path fill=\"none\"");
            self.color("stroke", color);
            self.attr_int("stroke-width", width as i64);
            self.buf.extend_from_slice(b" d=\"");
            self.open_stroke = Some(key);
        }
        // `M x y`, then `V y` or `H x` for each segment (all are vertical or horizontal).
        let mut last: Option<BackendCoord> = None;
        for &(x, y) in points {
            match last {
                None => {
                    self.buf.push(b'M');
                    self.int(x as i64);
                    self.buf.push(b' ');
                    self.int(y as i64);
                }
                Some((x_last, _)) if x_last == x => {
                    self.buf.push(b'V');
                    self.int(y as i64);
                }
                Some(_) => {
                    self.buf.push(b'H');
                    self.int(x as i64);
                }
            }
            last = Some((x, y));
        }
        true
    }

    /// Ends the open `<path>` of merged strokes, if one is: before any other element.
    fn close_stroke(&mut self) {
        if self.open_stroke.take().is_some() {
            self.buf.extend_from_slice(b"\"/>\n");
        }
    }

    /// ` points="x,y x,y "` (plotters' trailing space kept).
    fn points(&mut self, path: impl IntoIterator<Item = BackendCoord>) {
        self.buf.extend_from_slice(b" points=\"");
        for (x, y) in path {
            self.int(x as i64);
            self.buf.push(b',');
            self.int(y as i64);
            self.buf.push(b' ');
        }
        self.buf.push(b'"');
    }
}

/// `#RRGGBB`, upper-case hex.
fn push_hex(buf: &mut Vec<u8>, color: BackendColor) {
    const HEX: &[u8; 16] = b"0123456789ABCDEF";
    let (r, g, b) = color.rgb;
    let mut text = [b'#'; 7];
    for (k, v) in [r, g, b].into_iter().enumerate() {
        text[1 + 2 * k] = HEX[(v >> 4) as usize];
        text[2 + 2 * k] = HEX[(v & 15) as usize];
    }
    buf.extend_from_slice(&text);
}

/// plotters' escaping of text and attribute values (`< > & " '`); a value without any of them
/// is pushed whole.
/// Byte by byte: the five are ASCII, and no byte of a multi-byte UTF-8 sequence is.
fn escape_into(buf: &mut Vec<u8>, value: &str) {
    let special = |b: u8| matches!(b, b'<' | b'>' | b'&' | b'"' | b'\'');
    if !value.bytes().any(special) {
        buf.extend_from_slice(value.as_bytes());
        return;
    }
    for b in value.bytes() {
        match b {
            b'<' => buf.extend_from_slice(b"&lt;"),
            b'>' => buf.extend_from_slice(b"&gt;"),
            b'&' => buf.extend_from_slice(b"&amp;"),
            b'"' => buf.extend_from_slice(b"&quot;"),
            b'\'' => buf.extend_from_slice(b"&apos;"),
            other => buf.push(other),
        }
    }
}

/// The decimal text of `v`. The pixel coordinates are 0..10 000: written from a table of
/// digit pairs in copies of a fixed length, with no call to memcpy for a variable length
/// (which cost more than the digits); other numbers through itoa.
#[inline(always)]
fn push_int(buf: &mut Vec<u8>, v: i64) {
    /// "00" to "99".
    const PAIRS: &[u8; 200] = b"0001020304050607080910111213141516171819\
        2021222324252627282930313233343536373839\
        4041424344454647484950515253545556575859\
        6061626364656667686970717273747576777879\
        8081828384858687888990919293949596979899";
    let pair = |n: usize| -> &[u8; 2] { PAIRS[2 * n..].first_chunk().unwrap_or(b"00") };
    match v {
        0..10 => buf.push(b'0' + v as u8),
        10..100 => buf.extend_from_slice(pair(v as usize)),
        100..1000 => {
            buf.push(b'0' + (v / 100) as u8);
            buf.extend_from_slice(pair((v % 100) as usize));
        }
        1000..10_000 => {
            buf.extend_from_slice(pair((v / 100) as usize));
            buf.extend_from_slice(pair((v % 100) as usize));
        }
        _ => buf.extend_from_slice(itoa::Buffer::new().format(v).as_bytes()),
    }
}

impl DrawingBackend for SvgWriter<'_> {
    type ErrorType = std::io::Error;

    fn get_size(&self) -> (u32, u32) {
        self.size
    }

    fn ensure_prepared(&mut self) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        Ok(())
    }

    fn present(&mut self) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.close_stroke();
        if self.open {
            self.buf.extend_from_slice(b"</svg>\n");
            self.open = false;
            if let Some(path) = self.file {
                std::fs::write(path, &self.buf[..]).map_err(DrawingErrorKind::DrawingError)?;
            }
        }
        Ok(())
    }

    fn draw_pixel(
        &mut self,
        point: BackendCoord,
        color: BackendColor,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        if color.alpha == 0.0 {
            return Ok(());
        }
        self.close_stroke();
        self.buf.extend_from_slice(b"<rect");
        self.attr_int("x", point.0 as i64);
        self.attr_int("y", point.1 as i64);
        self.buf
            .extend_from_slice(b" width=\"1\" height=\"1\" stroke=\"none\"");
        self.opacity(color);
        self.color("fill", color);
        self.buf.extend_from_slice(b"/>\n");
        Ok(())
    }

    fn draw_line<S: BackendStyle>(
        &mut self,
        from: BackendCoord,
        to: BackendCoord,
        style: &S,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        let color = style.color();
        if color.alpha == 0.0 || self.merged_stroke(color, style.stroke_width(), &[from, to]) {
            return Ok(());
        }
        self.close_stroke();
        self.buf.extend_from_slice(b"<line");
        self.opacity(color);
        self.color("stroke", color);
        self.attr_int("stroke-width", style.stroke_width() as i64);
        self.attr_int("x1", from.0 as i64);
        self.attr_int("y1", from.1 as i64);
        self.attr_int("x2", to.0 as i64);
        self.attr_int("y2", to.1 as i64);
        self.buf.extend_from_slice(b"/>\n");
        Ok(())
    }

    fn draw_rect<S: BackendStyle>(
        &mut self,
        upper_left: BackendCoord,
        bottom_right: BackendCoord,
        style: &S,
        fill: bool,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        let color = style.color();
        if color.alpha == 0.0 {
            return Ok(());
        }
        self.close_stroke();
        self.buf.extend_from_slice(b"<rect");
        self.attr_int("x", upper_left.0 as i64);
        self.attr_int("y", upper_left.1 as i64);
        self.attr_int("width", bottom_right.0 as i64 - upper_left.0 as i64);
        self.attr_int("height", bottom_right.1 as i64 - upper_left.1 as i64);
        self.opacity(color);
        if fill {
            self.color("fill", color);
            self.buf.extend_from_slice(b" stroke=\"none\"");
        } else {
            self.buf.extend_from_slice(b" fill=\"none\"");
            self.color("stroke", color);
        }
        self.buf.extend_from_slice(b"/>\n");
        Ok(())
    }

    fn draw_path<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        path: I,
        style: &S,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        let color = style.color();
        if color.alpha == 0.0 {
            return Ok(());
        }
        // Collected into a buffer kept for the next: whether the stroke merges depends on all
        // its segments. An empty polyline stays an element (it draws nothing either way).
        let mut points = std::mem::take(&mut self.points);
        points.clear();
        points.extend(path);
        let merged = self.merged_stroke(color, style.stroke_width(), &points);
        if !merged {
            self.close_stroke();
            self.buf.extend_from_slice(b"<polyline fill=\"none\"");
            self.opacity(color);
            self.color("stroke", color);
            self.attr_int("stroke-width", style.stroke_width() as i64);
            self.points(points.iter().copied());
            self.buf.extend_from_slice(b"/>\n");
        }
        self.points = points;
        Ok(())
    }

    fn fill_polygon<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        path: I,
        style: &S,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        let color = style.color();
        if color.alpha == 0.0 {
            return Ok(());
        }
        self.close_stroke();
        self.buf.extend_from_slice(b"<polygon");
        self.opacity(color);
        self.color("fill", color);
        self.points(path);
        self.buf.extend_from_slice(b"/>\n");
        Ok(())
    }

    fn draw_circle<S: BackendStyle>(
        &mut self,
        center: BackendCoord,
        radius: u32,
        style: &S,
        fill: bool,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        let color = style.color();
        if color.alpha == 0.0 {
            return Ok(());
        }
        self.close_stroke();
        self.buf.extend_from_slice(b"<circle");
        self.attr_int("cx", center.0 as i64);
        self.attr_int("cy", center.1 as i64);
        self.attr_int("r", radius as i64);
        self.opacity(color);
        if fill {
            self.color("fill", color);
            self.buf.extend_from_slice(b" stroke=\"none\"");
        } else {
            self.buf.extend_from_slice(b" fill=\"none\"");
            self.color("stroke", color);
        }
        self.attr_int("stroke-width", style.stroke_width() as i64);
        self.buf.extend_from_slice(b"/>\n");
        Ok(())
    }

    fn draw_text<TStyle: BackendTextStyle>(
        &mut self,
        text: &str,
        style: &TStyle,
        pos: BackendCoord,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        let color = style.color();
        if color.alpha == 0.0 {
            return Ok(());
        }
        self.close_stroke();
        let (x0, y0) = pos;
        let anchor = style.anchor();
        self.buf.extend_from_slice(b"<text");
        self.attr_int("x", x0 as i64);
        self.attr_int("y", y0 as i64);
        self.buf.extend_from_slice(match anchor.v_pos {
            VPos::Top => b" dy=\"0.76em\"".as_slice(),
            VPos::Center => b" dy=\"0.5ex\"",
            VPos::Bottom => b" dy=\"-0.5ex\"",
        });
        self.buf.extend_from_slice(match anchor.h_pos {
            HPos::Left => b" text-anchor=\"start\"".as_slice(),
            HPos::Right => b" text-anchor=\"end\"",
            HPos::Center => b" text-anchor=\"middle\"",
        });
        self.attr("font-family", style.family().as_str());
        let size = self.font_size.get(style.size() / 1.24);
        self.buf.extend_from_slice(b" font-size=\"");
        self.buf.extend_from_slice(size.as_bytes());
        self.buf.push(b'"');
        self.opacity(color);
        self.color("fill", color);
        match style.style() {
            FontStyle::Normal => {}
            FontStyle::Bold => self.buf.extend_from_slice(b" font-weight=\"bold\""),
            other => self.attr("font-style", other.as_str()),
        }
        let degrees = match style.transform() {
            FontTransform::Rotate90 => Some(90),
            FontTransform::Rotate180 => Some(180),
            FontTransform::Rotate270 => Some(270),
            FontTransform::None => None,
        };
        if let Some(d) = degrees {
            self.buf.extend_from_slice(b" transform=\"rotate(");
            self.int(d);
            self.buf.extend_from_slice(b", ");
            self.int(x0 as i64);
            self.buf.extend_from_slice(b", ");
            self.int(y0 as i64);
            self.buf.extend_from_slice(b")\"");
        }
        self.buf.extend_from_slice(b">\n");
        escape_into(self.buf, text);
        self.buf.extend_from_slice(b"\n</text>\n");
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn escaping_is_plotters_and_numbers_are_display() {
        let mut s = Vec::new();
        escape_into(&mut s, "a<b & 'c' \"d\" ‖é‖>");
        assert_eq!(
            s,
            "a&lt;b &amp; &apos;c&apos; &quot;d&quot; ‖é‖&gt;".as_bytes()
        );
        const VALUES: [i64; 13] = [
            0,
            7,
            -7,
            10,
            99,
            100,
            999,
            1000,
            9999,
            10_000,
            -100,
            i64::MAX,
            i64::MIN,
        ];
        let mut ints = Vec::new();
        for v in VALUES {
            push_int(&mut ints, v);
            ints.push(b' ');
        }
        let expected: String = VALUES.iter().map(|v| format!("{v} ")).collect();
        assert_eq!(ints, expected.as_bytes());
        let mut r = Repeated::default();
        assert_eq!(r.get(1.0), "1");
        assert_eq!(r.get(0.85), "0.85");
        assert_eq!(r.get(13.0 / 1.24), format!("{}", 13.0 / 1.24));
        let mut hex = Vec::new();
        push_hex(
            &mut hex,
            BackendColor {
                alpha: 1.0,
                rgb: (0, 114, 178),
            },
        );
        assert_eq!(hex, b"#0072B2");
    }
}
