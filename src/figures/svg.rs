//! A small, deterministic SVG line-chart writer: linear or logarithmic axes with "nice" ticks,
//! polylines, crossed points (failing values), horizontal limit lines (over the whole width or
//! an abscissa range) with their names, shaded abscissa intervals, a categorical axis for band
//! plots, and a legend (one column when a label is too long for two).
//!
//! Every design (palette colour) also has its own dash pattern and marker shape, so a
//! black-and-white print tells the designs apart; a design's second quantity (`dashed`: the
//! right bearing, the absolute displacement) is drawn thinner with hollow markers.
//!
//! The writer lays every text out with the shipped font's advance widths ([`super::text`])
//! and keeps a record of each text element's box ([`Layout`], [`Chart::render`]): titles and
//! axis labels wrap or shrink to fit, the left margin grows with the tick labels, and each
//! limit line's label is placed by a collision check (away from the curves, from the other
//! labels and inside the plot; a label with no free place is left to the legend).
//!
//! Written by hand rather than with a plotting crate so that every element carries an
//! `id`/`class`/`<title>` that tests and readers can find, and the same input gives
//! byte-identical SVG. Every number becomes text through [`crate::fmt`].

use super::text;
use crate::fmt;
use crate::fmt::escape::html as escape;

/// Colours by design index (colour-blind-safe palette, Okabe–Ito).
pub const PALETTE: [&str; 8] = [
    "#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9", "#F0E442", "#000000",
];

/// One curve of a chart.
#[derive(Debug, Clone, Default)]
pub struct Curve {
    /// Legend text (input text: escaped when written).
    pub label: String,
    /// Points `(x, y)` in the axis units.
    pub points: Vec<(f64, f64)>,
    /// Stroke colour.
    pub color: &'static str,
    /// A design's second quantity (e.g. the right bearing): drawn thinner, with hollow
    /// markers (the dash pattern and marker shape are the colour's, i.e. the design's).
    pub dashed: bool,
    /// Draw a marker at each point (band levels); otherwise a few markers along the curve.
    pub markers: bool,
}

/// A horizontal limit line.
#[derive(Debug, Clone, Default)]
pub struct LimitLine {
    /// Name shown next to the line and in the legend (`limit 4 mm`).
    pub label: String,
    /// Ordinate in the axis unit.
    pub y: f64,
    /// Stroke colour.
    pub color: &'static str,
    /// Abscissa range the line covers, in the axis unit (`None`: the whole width). A band
    /// requirement is drawn over its bands only.
    pub x_range: Option<(f64, f64)>,
}

/// A shaded vertical strip: an abscissa interval (a passing range).
#[derive(Debug, Clone, Default)]
pub struct Shade {
    /// Name in the legend and the element's `<title>`.
    pub label: String,
    /// Abscissa interval in the axis unit.
    pub from: f64,
    /// End of the interval.
    pub to: f64,
    /// Fill colour (drawn translucent).
    pub color: &'static str,
}

/// Points marked with a cross (the speeds where a rule fails), drawn over the curves.
#[derive(Debug, Clone, Default)]
pub struct Crosses {
    /// Name in the legend and the element's `<title>`.
    pub label: String,
    /// Points `(x, y)` in the axis units.
    pub points: Vec<(f64, f64)>,
    /// Stroke colour.
    pub color: &'static str,
}

/// A chart.
#[derive(Debug, Clone, Default)]
pub struct Chart {
    /// Element id of the `<svg>` (`fig-rail-displacement`).
    pub id: String,
    /// Title above the plot.
    pub title: String,
    /// Abscissa label with unit.
    pub x_label: String,
    /// Ordinate label with unit.
    pub y_label: String,
    /// Curves.
    pub curves: Vec<Curve>,
    /// Limit lines.
    pub limits: Vec<LimitLine>,
    /// Categorical abscissa: point `x = i` is labelled `categories[i]` (band centres).
    pub categories: Option<Vec<String>>,
    /// Include y = 0 in the range.
    pub include_zero: bool,
    /// Logarithmic abscissa (positive values only; ticks at 1, 2, 5 × 10ⁿ).
    pub log_x: bool,
    /// Shaded abscissa intervals, drawn under the curves.
    pub shades: Vec<Shade>,
    /// Crossed points, drawn over the curves.
    pub crosses: Vec<Crosses>,
}

/// Width of every figure.
const W: f64 = 760.0;
/// Plot height.
const PH: f64 = 328.0;
const RIGHT: f64 = 20.0;
/// Smallest left margin (the tick labels and the y label may need more).
const MIN_LEFT: f64 = 60.0;
/// Font sizes: title, labels and ticks, the smallest an axis label shrinks to.
const TITLE_SIZE: f64 = 14.0;
const SIZE: f64 = 12.0;
const MIN_SIZE: f64 = 9.0;
/// Line pitch of wrapped titles and labels.
const TITLE_LINE: f64 = 17.0;
const LINE: f64 = 14.0;

/// Dash patterns by design (palette index); the first is solid.
const DASHES: [&str; 6] = ["", "7 3", "2 2", "9 3 2 3", "4 4", "1 3"];
/// Marker shapes by design (palette index).
const MARKERS: [Marker; 6] = [
    Marker::Circle,
    Marker::Square,
    Marker::Triangle,
    Marker::Diamond,
    Marker::TriangleDown,
    Marker::Plus,
];

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Marker {
    Circle,
    Square,
    Triangle,
    Diamond,
    TriangleDown,
    Plus,
}

/// The SVG of a marker centred at `(x, y)`, filled with `color` or hollow (white fill).
fn marker(m: Marker, x: f64, y: f64, color: &str, hollow: bool) -> String {
    let c = fmt::coord;
    let fill = if hollow { "#ffffff" } else { color };
    let r = 3.2;
    // Every shape names its centre, so a reader (or a test) finds the point it marks.
    let at = format!("class=\"marker\" data-x=\"{}\" data-y=\"{}\" ", c(x), c(y));
    let shape = match m {
        Marker::Circle => format!(
            "<circle cx=\"{}\" cy=\"{}\" r=\"{}\" fill=\"{fill}\" stroke=\"{color}\"/>",
            c(x),
            c(y),
            c(r)
        ),
        Marker::Square => format!(
            "<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"{fill}\" stroke=\"{color}\"/>",
            c(x - r * 0.9),
            c(y - r * 0.9),
            c(1.8 * r),
            c(1.8 * r)
        ),
        Marker::Plus => format!(
            "<path d=\"M {} {} L {} {} M {} {} L {} {}\" stroke=\"{color}\" stroke-width=\"1.6\" fill=\"none\"/>",
            c(x - r),
            c(y),
            c(x + r),
            c(y),
            c(x),
            c(y - r),
            c(x),
            c(y + r)
        ),
        Marker::Triangle | Marker::TriangleDown | Marker::Diamond => {
            let pts: Vec<(f64, f64)> = match m {
                Marker::Triangle => vec![(0.0, -1.2), (1.1, 0.8), (-1.1, 0.8)],
                Marker::TriangleDown => vec![(0.0, 1.2), (1.1, -0.8), (-1.1, -0.8)],
                _ => vec![(0.0, -1.3), (1.1, 0.0), (0.0, 1.3), (-1.1, 0.0)],
            };
            let d: Vec<String> = pts
                .iter()
                .map(|(dx, dy)| format!("{},{}", c(x + dx * r), c(y + dy * r)))
                .collect();
            format!(
                "<polygon points=\"{}\" fill=\"{fill}\" stroke=\"{color}\"/>",
                d.join(" ")
            )
        }
    };
    // `<circle …` → `<circle class="marker" data-x=… …`.
    match shape.split_once(' ') {
        Some((tag, rest)) => format!("{tag} {at}{rest}"),
        None => shape,
    }
}

/// What a text element of a figure is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TextRole {
    /// A line of the title.
    Title,
    /// A line of the abscissa label.
    XLabel,
    /// A line of the ordinate label (rotated; its box is the rotated box).
    YLabel,
    /// A tick label.
    Tick,
    /// A limit line's label in the plot.
    LimitLabel,
    /// A legend entry's text.
    Legend,
}

/// The box a text element covers, in SVG units, as the writer laid it out.
#[derive(Debug, Clone, PartialEq)]
pub struct TextBox {
    /// What it is.
    pub role: TextRole,
    /// The text.
    pub text: String,
    /// Left.
    pub x0: f64,
    /// Top.
    pub y0: f64,
    /// Right.
    pub x1: f64,
    /// Bottom.
    pub y1: f64,
}

impl TextBox {
    /// Whether two boxes overlap (touching edges do not).
    pub fn overlaps(&self, o: &TextBox) -> bool {
        self.x0 < o.x1 && o.x0 < self.x1 && self.y0 < o.y1 && o.y0 < self.y1
    }
}

/// The writer's layout of a chart: the view box, the plot area and every text element's box.
#[derive(Debug, Clone, PartialEq)]
pub struct Layout {
    /// View box width.
    pub width: f64,
    /// View box height.
    pub height: f64,
    /// Plot area: left, top, right, bottom.
    pub plot: (f64, f64, f64, f64),
    /// Every text element.
    pub texts: Vec<TextBox>,
    /// The limit lines whose label has no free place in the plot (named in the legend only).
    pub unlabelled_limits: Vec<String>,
}

/// The box of a line of text with its baseline at `(x, y)`, anchored `start`, `middle` or `end`.
fn text_box(
    role: TextRole,
    t: &str,
    x: f64,
    y: f64,
    anchor: &str,
    size: f64,
    bold: bool,
) -> TextBox {
    let w = text::width(t, size, bold);
    let (asc, desc) = text::ascent_descent(size);
    let x0 = match anchor {
        "end" => x - w,
        "middle" => x - w / 2.0,
        _ => x,
    };
    TextBox {
        role,
        text: t.to_string(),
        x0,
        y0: y - asc,
        x1: x0 + w,
        y1: y + desc,
    }
}

/// The largest size from `SIZE` down to `MIN_SIZE` at which `t` is at most `max` wide, and the
/// lines it is broken into at that size (one line unless even `MIN_SIZE` is too wide).
fn fit(t: &str, max: f64) -> (f64, Vec<String>) {
    let mut size = SIZE;
    while size > MIN_SIZE && text::width(t, size, false) > max {
        size -= 0.5;
    }
    if text::width(t, size, false) <= max {
        (size, vec![t.to_string()])
    } else {
        (MIN_SIZE, text::wrap(t, MIN_SIZE, false, max))
    }
}

/// Whether the segment `a`–`b` meets the box.
fn segment_hits(a: (f64, f64), b: (f64, f64), bx: &TextBox) -> bool {
    let inside = |p: (f64, f64)| p.0 >= bx.x0 && p.0 <= bx.x1 && p.1 >= bx.y0 && p.1 <= bx.y1;
    if inside(a) || inside(b) {
        return true;
    }
    // Liang–Barsky clipping of the segment against the box.
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let mut t0: f64 = 0.0;
    let mut t1: f64 = 1.0;
    for (p, q) in [
        (-dx, a.0 - bx.x0),
        (dx, bx.x1 - a.0),
        (-dy, a.1 - bx.y0),
        (dy, bx.y1 - a.1),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return false;
            }
        } else {
            let r = q / p;
            if p < 0.0 {
                t0 = t0.max(r);
            } else {
                t1 = t1.min(r);
            }
            if t0 > t1 {
                return false;
            }
        }
    }
    true
}

/// "Nice" tick step for a range spanning `span` with about `target` ticks.
fn nice_step(span: f64, target: f64) -> f64 {
    if span <= 0.0 || !span.is_finite() {
        return 1.0;
    }
    let raw = span / target;
    let mag = 10f64.powf(raw.log10().floor());
    let f = raw / mag;
    let m = if f < 1.5 {
        1.0
    } else if f < 2.25 {
        2.0
    } else if f < 3.5 {
        2.5
    } else if f < 7.5 {
        5.0
    } else {
        10.0
    };
    m * mag
}

/// Axis range and ticks covering `[lo, hi]`.
fn axis(lo: f64, hi: f64) -> (f64, f64, f64) {
    let (mut lo, mut hi) = (lo, hi);
    if !(lo.is_finite() && hi.is_finite()) {
        return (0.0, 1.0, 0.2);
    }
    if hi - lo <= 1e-12 * (hi.abs() + lo.abs()).max(1e-300) {
        let pad = if lo == 0.0 { 1.0 } else { lo.abs() * 0.1 };
        lo -= pad;
        hi += pad;
    }
    let step = nice_step(hi - lo, 6.0);
    let a = (lo / step).floor() * step;
    let b = (hi / step).ceil() * step;
    (a, b, step)
}

fn ticks(a: f64, b: f64, step: f64) -> Vec<f64> {
    let n = ((b - a) / step).round() as i64;
    (0..=n).map(|i| a + i as f64 * step).collect()
}

impl Chart {
    /// Adds one design's solid curve with a marker at each point and, unless `crossed` is
    /// empty, its crossed points (`crossed.0` names them in the legend).
    pub fn add_series(
        &mut self,
        label: String,
        color: &'static str,
        points: Vec<(f64, f64)>,
        crossed: (String, Vec<(f64, f64)>),
    ) {
        self.curves.push(Curve {
            label,
            points,
            color,
            dashed: false,
            markers: true,
        });
        let (label, points) = crossed;
        if !points.is_empty() {
            self.crosses.push(Crosses {
                label,
                points,
                color,
            });
        }
    }

    /// The chart as a standalone SVG document (no XML declaration, so it can be inlined).
    pub fn to_svg(&self) -> String {
        self.render().0
    }

    /// The writer's layout of the chart: every text element's box (see [`Chart::render`]).
    pub fn layout(&self) -> Layout {
        self.render().1
    }

    /// The SVG and the layout it was written from.
    pub fn render(&self) -> (String, Layout) {
        let c = fmt::coord;
        let mut texts: Vec<TextBox> = Vec::new();
        let mut unlabelled = Vec::new();

        // On a logarithmic axis every abscissa is placed by its log10.
        let tx = |x: f64| {
            if self.log_x {
                if x > 0.0 { x.log10() } else { f64::NAN }
            } else {
                x
            }
        };
        let mut xs: Vec<f64> = self
            .curves
            .iter()
            .flat_map(|c| c.points.iter().map(|p| tx(p.0)))
            .chain(
                self.limits
                    .iter()
                    .filter_map(|l| l.x_range)
                    .flat_map(|(a, b)| [tx(a), tx(b)]),
            )
            .chain(self.shades.iter().flat_map(|s| [tx(s.from), tx(s.to)]))
            .chain(
                self.crosses
                    .iter()
                    .flat_map(|x| x.points.iter().map(|p| tx(p.0))),
            )
            .collect();
        let mut ys: Vec<f64> = self
            .curves
            .iter()
            .flat_map(|c| c.points.iter().map(|p| p.1))
            .chain(
                self.crosses
                    .iter()
                    .flat_map(|x| x.points.iter().map(|p| p.1)),
            )
            .collect();
        ys.extend(self.limits.iter().map(|l| l.y));
        xs.retain(|v| v.is_finite());
        ys.retain(|v| v.is_finite());
        if self.include_zero {
            ys.push(0.0);
        }
        let ext = |v: &[f64]| {
            v.iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
                    (a.min(x), b.max(x))
                })
        };
        let (x0, x1, xstep) = match &self.categories {
            Some(c) => (-0.5, c.len().max(1) as f64 - 0.5, 1.0),
            None if self.log_x => {
                let (a, b) = ext(&xs);
                if a.is_finite() && b > a {
                    // Half a one-third octave of room at each end.
                    (a - 0.05, b + 0.05, 1.0)
                } else if a.is_finite() {
                    (a - 0.5, a + 0.5, 1.0)
                } else {
                    (0.0, 1.0, 1.0)
                }
            }
            None => {
                let (a, b) = ext(&xs);
                // Time and position axes start where the data start: no padding.
                let step = nice_step(b - a, 8.0);
                if a.is_finite() && b > a {
                    (a, b, step)
                } else {
                    axis(a, b)
                }
            }
        };
        let (ylo, yhi) = ext(&ys);
        let (y0, y1, ystep) = axis(ylo, yhi);
        let yt = ticks(y0, y1, ystep);
        let y_tick_text: Vec<String> = yt.iter().map(|&t| fmt::tick(t, ystep)).collect();

        // Title: wrapped to the width, up to three lines, then smaller.
        let mut title_size = TITLE_SIZE;
        let mut title_lines = text::wrap(&self.title, title_size, true, W - 20.0);
        while title_lines.len() > 3 && title_size > SIZE {
            title_size -= 1.0;
            title_lines = text::wrap(&self.title, title_size, true, W - 20.0);
        }
        let top = 20.0 + TITLE_LINE * (title_lines.len() as f64 - 1.0) + 16.0;

        // Left margin: the y label's lines, then the widest tick label.
        let (ylab_size, ylab_lines) = fit(&self.y_label, PH);
        let widest_tick = y_tick_text
            .iter()
            .map(|t| text::width(t, SIZE, false))
            .fold(0.0, f64::max);
        let ylab_block = LINE * ylab_lines.len() as f64;
        let left = (6.0 + ylab_block + 6.0 + widest_tick + 6.0).max(MIN_LEFT);
        let pw = W - left - RIGHT;
        let (xlab_size, xlab_lines) = fit(&self.x_label, pw);
        let bottom = 18.0 + 8.0 + LINE * xlab_lines.len() as f64 + 12.0;
        let h = top + PH + bottom;

        // `sx` takes axis coordinates (log10 already applied); `px` takes data values.
        let sx = |x: f64| left + (x - x0) / (x1 - x0) * pw;
        let px = |x: f64| sx(tx(x));
        let sy = |y: f64| top + (1.0 - (y - y0) / (y1 - y0)) * PH;

        // Legend: entries, one or two columns, text shrunk or cut to fit.
        let entries: Vec<(&str, &'static str, LegendKey)> = self
            .curves
            .iter()
            .map(|cv| (cv.label.as_str(), cv.color, LegendKey::Curve(cv.dashed)))
            .chain(
                self.limits
                    .iter()
                    .map(|l| (l.label.as_str(), l.color, LegendKey::Limit)),
            )
            .chain(
                self.shades
                    .iter()
                    .map(|h| (h.label.as_str(), h.color, LegendKey::Shade)),
            )
            .chain(
                self.crosses
                    .iter()
                    .map(|x| (x.label.as_str(), x.color, LegendKey::Cross)),
            )
            .collect();
        let key_w = 36.0;
        let longest = entries
            .iter()
            .map(|e| text::width(e.0, SIZE, false))
            .fold(0.0, f64::max);
        let columns = if longest + key_w + 12.0 <= pw / 2.0 {
            2
        } else {
            1
        };
        let column_w = if columns == 2 {
            pw / 2.0
        } else {
            W - left - 8.0
        };
        let legend_rows = entries.len().div_ceil(columns);
        let legend_h = 18.0 * legend_rows as f64 + 8.0;
        let height = h + legend_h;

        let mut s = String::new();
        s.push_str(&format!(
            "<svg xmlns=\"http://www.w3.org/2000/svg\" id=\"{}\" class=\"figure\" width=\"{}\" height=\"{}\" viewBox=\"0 0 {} {}\" font-family=\"{}, sans-serif\" font-size=\"12\">\n",
            escape(&self.id),
            c(W),
            c(height),
            c(W),
            c(height),
            super::raster::FONT_FAMILY,
        ));
        s.push_str(&format!("<title>{}</title>\n", escape(&self.title)));
        s.push_str(&format!(
            "<rect x=\"0\" y=\"0\" width=\"{}\" height=\"{}\" fill=\"#ffffff\"/>\n",
            c(W),
            c(height)
        ));
        s.push_str(&format!(
            "<text class=\"chart-title\" x=\"{}\" y=\"20\" text-anchor=\"middle\" font-size=\"{}\" font-weight=\"bold\">",
            c(W / 2.0),
            c(title_size)
        ));
        for (i, line) in title_lines.iter().enumerate() {
            let y = 20.0 + TITLE_LINE * i as f64;
            s.push_str(&format!(
                "<tspan x=\"{}\" y=\"{}\">{}</tspan>",
                c(W / 2.0),
                c(y),
                escape(line)
            ));
            texts.push(text_box(
                TextRole::Title,
                line,
                W / 2.0,
                y,
                "middle",
                title_size,
                true,
            ));
        }
        s.push_str("</text>\n");

        // Grid and ticks.
        s.push_str("<g class=\"axes\" stroke=\"#cccccc\" stroke-width=\"0.5\">\n");
        for &t in &yt {
            s.push_str(&format!(
                "<line x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\"/>\n",
                c(left),
                c(sy(t)),
                c(left + pw),
                c(sy(t))
            ));
        }
        let xt: Vec<(f64, String)> = match &self.categories {
            Some(cats) => {
                // At most ~12 labels, and never two that touch.
                let widest = cats
                    .iter()
                    .map(|l| text::width(l, SIZE, false))
                    .fold(0.0, f64::max);
                let pitch = pw / cats.len().max(1) as f64;
                let every = cats
                    .len()
                    .div_ceil(12)
                    .max(((widest + 6.0) / pitch).ceil() as usize)
                    .max(1);
                cats.iter()
                    .enumerate()
                    .filter(|(i, _)| i % every == 0)
                    .map(|(i, l)| (i as f64, l.clone()))
                    .collect()
            }
            None if self.log_x => {
                let mut t = Vec::new();
                for k in (x0.floor() as i32)..=(x1.ceil() as i32) {
                    for m in [1.0, 2.0, 5.0] {
                        let v = m * 10f64.powi(k);
                        let lv = v.log10();
                        if lv >= x0 - 1e-12 && lv <= x1 + 1e-12 {
                            t.push((lv, fmt::log_tick(v)));
                        }
                    }
                }
                t
            }
            None => {
                let first = (x0 / xstep).ceil() * xstep;
                let n = ((x1 - first) / xstep + 1e-9).floor() as i64;
                (0..=n)
                    .map(|i| first + i as f64 * xstep)
                    .map(|t| (t, fmt::tick(t, xstep)))
                    .collect()
            }
        };
        for (t, _) in &xt {
            s.push_str(&format!(
                "<line x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\"/>\n",
                c(sx(*t)),
                c(top),
                c(sx(*t)),
                c(top + PH)
            ));
        }
        s.push_str("</g>\n");
        s.push_str(&format!(
            "<rect class=\"frame\" x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"none\" stroke=\"#000000\"/>\n",
            c(left),
            c(top),
            c(pw),
            c(PH)
        ));
        s.push_str("<g class=\"tick-labels\" fill=\"#000000\">\n");
        for (&t, label) in yt.iter().zip(&y_tick_text) {
            let (x, y) = (left - 6.0, sy(t) + 4.0);
            s.push_str(&format!(
                "<text x=\"{}\" y=\"{}\" text-anchor=\"end\">{}</text>\n",
                c(x),
                c(y),
                label
            ));
            texts.push(text_box(TextRole::Tick, label, x, y, "end", SIZE, false));
        }
        for (t, l) in &xt {
            let (x, y) = (sx(*t), top + PH + 18.0);
            // A label at an end of the axis stays inside the figure.
            let w = text::width(l, SIZE, false);
            let x = x.clamp(w / 2.0 + 1.0, W - w / 2.0 - 1.0);
            s.push_str(&format!(
                "<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">{}</text>\n",
                c(x),
                c(y),
                escape(l)
            ));
            texts.push(text_box(TextRole::Tick, l, x, y, "middle", SIZE, false));
        }
        s.push_str("</g>\n");
        s.push_str(&format!(
            "<text class=\"x-label\" x=\"{}\" y=\"{}\" text-anchor=\"middle\" font-size=\"{}\">",
            c(left + pw / 2.0),
            c(top + PH + 40.0),
            c(xlab_size)
        ));
        for (i, line) in xlab_lines.iter().enumerate() {
            let (x, y) = (left + pw / 2.0, top + PH + 40.0 + LINE * i as f64);
            s.push_str(&format!(
                "<tspan x=\"{}\" y=\"{}\">{}</tspan>",
                c(x),
                c(y),
                escape(line)
            ));
            texts.push(text_box(
                TextRole::XLabel,
                line,
                x,
                y,
                "middle",
                xlab_size,
                false,
            ));
        }
        s.push_str("</text>\n");
        // The y label reads upwards; line i's baseline is at x = 6 + LINE·(i + 1) − descent.
        let mid = top + PH / 2.0;
        let (_, ydesc) = text::ascent_descent(ylab_size);
        s.push_str(&format!(
            "<text class=\"y-label\" x=\"0\" y=\"0\" text-anchor=\"middle\" font-size=\"{}\" transform=\"translate({} {}) rotate(-90)\">",
            c(ylab_size),
            c(6.0 + LINE - ydesc),
            c(mid),
        ));
        for (i, line) in ylab_lines.iter().enumerate() {
            s.push_str(&format!(
                "<tspan x=\"0\" y=\"{}\">{}</tspan>",
                c(LINE * i as f64),
                escape(line)
            ));
            // Rotated by −90°: the line's extent along the text runs up the page.
            let b = text_box(TextRole::YLabel, line, 0.0, 0.0, "middle", ylab_size, false);
            let base = 6.0 + LINE - ydesc + LINE * i as f64;
            texts.push(TextBox {
                role: TextRole::YLabel,
                text: line.clone(),
                x0: base + b.y0,
                x1: base + b.y1,
                y0: mid - b.x1,
                y1: mid - b.x0,
            });
        }
        s.push_str("</text>\n");

        // Curves, clipped to the plot area.
        s.push_str(&format!(
            "<clipPath id=\"{}-clip\"><rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\"/></clipPath>\n",
            escape(&self.id),
            c(left),
            c(top),
            c(pw),
            c(PH)
        ));
        for (i, sh) in self.shades.iter().enumerate() {
            let (a, b) = (px(sh.from).max(left), px(sh.to).min(left + pw));
            s.push_str(&format!(
                "<g class=\"shade\" id=\"{}-h{i}\"><title>{}</title>\n<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"{}\" fill-opacity=\"0.15\"/>\n</g>\n",
                escape(&self.id),
                escape(&sh.label),
                c(a),
                c(top),
                c((b - a).max(0.0)),
                c(PH),
                sh.color
            ));
        }
        // Pixel points of every curve and cross, for the labels' collision check.
        let mut data: Vec<Vec<(f64, f64)>> = Vec::new();
        for (i, cv) in self.curves.iter().enumerate() {
            let style = style_of(cv.color);
            s.push_str(&format!(
                "<g class=\"series\" id=\"{}-s{i}\" clip-path=\"url(#{}-clip)\"><title>{}</title>\n",
                escape(&self.id),
                escape(&self.id),
                escape(&cv.label)
            ));
            let pts: Vec<(f64, f64)> = cv
                .points
                .iter()
                .filter(|p| p.0.is_finite() && p.1.is_finite())
                .map(|&(x, y)| (px(x), sy(y)))
                .filter(|p| p.0.is_finite())
                .collect();
            let text_pts: Vec<String> = pts
                .iter()
                .map(|&(x, y)| format!("{},{}", c(x), c(y)))
                .collect();
            let dash = match DASHES[style % DASHES.len()] {
                "" => String::new(),
                d => format!(" stroke-dasharray=\"{d}\""),
            };
            let width = if cv.dashed { "0.8" } else { "1.3" };
            s.push_str(&format!(
                "<polyline fill=\"none\" stroke=\"{}\" stroke-width=\"{width}\"{dash} points=\"{}\"/>\n",
                cv.color,
                text_pts.join(" ")
            ));
            let shape = MARKERS[style % MARKERS.len()];
            let at: Vec<usize> = if cv.markers || pts.len() <= 12 {
                (0..pts.len()).collect()
            } else {
                // Eight markers along the curve, staggered by design so they do not stack.
                let n = pts.len();
                (0..8)
                    .map(|k| {
                        let f = (k as f64 + 0.25 + 0.125 * (style % 4) as f64) / 8.0;
                        ((f * n as f64) as usize).min(n - 1)
                    })
                    .collect()
            };
            for k in at {
                let (x, y) = pts[k];
                s.push_str(&marker(shape, x, y, cv.color, cv.dashed));
                s.push('\n');
            }
            s.push_str("</g>\n");
            data.push(pts);
        }
        for (i, x) in self.crosses.iter().enumerate() {
            s.push_str(&format!(
                "<g class=\"crosses\" id=\"{}-x{i}\" clip-path=\"url(#{}-clip)\"><title>{}</title>\n",
                escape(&self.id),
                escape(&self.id),
                escape(&x.label)
            ));
            let mut pts = Vec::new();
            for &(xv, yv) in x
                .points
                .iter()
                .filter(|p| p.0.is_finite() && p.1.is_finite())
            {
                let (cx, cy) = (px(xv), sy(yv));
                if !cx.is_finite() {
                    continue;
                }
                pts.push((cx, cy));
                s.push_str(&format!(
                    "<path class=\"cross\" data-x=\"{}\" data-y=\"{}\" d=\"M {} {} L {} {} M {} {} L {} {}\" stroke=\"{}\" stroke-width=\"2\" fill=\"none\"/>\n",
                    c(cx),
                    c(cy),
                    c(cx - 5.0),
                    c(cy - 5.0),
                    c(cx + 5.0),
                    c(cy + 5.0),
                    c(cx - 5.0),
                    c(cy + 5.0),
                    c(cx + 5.0),
                    c(cy - 5.0),
                    x.color
                ));
            }
            s.push_str("</g>\n");
            // A cross is a 10 × 10 box: its two diagonals stand for it.
            for &(cx, cy) in &pts {
                data.push(vec![(cx - 5.0, cy - 5.0), (cx + 5.0, cy + 5.0)]);
                data.push(vec![(cx - 5.0, cy + 5.0), (cx + 5.0, cy - 5.0)]);
            }
        }
        // Limit lines, then their labels placed where they meet nothing.
        let lines: Vec<(f64, f64, f64)> = self
            .limits
            .iter()
            .map(|l| {
                let (xa, xb) = match l.x_range {
                    Some((a, b)) => (px(a).max(left), px(b).min(left + pw)),
                    None => (left, left + pw),
                };
                (sy(l.y), xa, xb)
            })
            .collect();
        let mut placed: Vec<TextBox> = Vec::new();
        for (i, l) in self.limits.iter().enumerate() {
            let (y, xa, xb) = lines[i];
            let short = l.label.split(" (").next().unwrap_or(&l.label);
            let label = self.place_label(
                short,
                (y, xa, xb),
                (left, top, left + pw, top + PH),
                &data,
                &lines,
                &placed,
            );
            s.push_str(&format!(
                "<g class=\"limit\" id=\"{}-l{i}\"><title>{}</title>\n<line x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" stroke=\"{}\" stroke-width=\"1.5\" stroke-dasharray=\"2 3\"/>\n",
                escape(&self.id),
                escape(&l.label),
                c(xa),
                c(y),
                c(xb),
                c(y),
                l.color,
            ));
            match label {
                Some((b, x, baseline, anchor)) => {
                    s.push_str(&format!(
                        "<text class=\"limit-label\" x=\"{}\" y=\"{}\" text-anchor=\"{anchor}\" fill=\"{}\" stroke=\"#ffffff\" stroke-width=\"3\" paint-order=\"stroke\">{}</text>\n",
                        c(x),
                        c(baseline),
                        l.color,
                        escape(short)
                    ));
                    placed.push(b);
                }
                None => unlabelled.push(l.label.clone()),
            }
            s.push_str("</g>\n");
        }
        texts.extend(placed);

        // Legend below the plot.
        s.push_str("<g class=\"legend\">\n");
        for (i, (label, color, key)) in entries.iter().enumerate() {
            let x = left + (i % columns) as f64 * column_w;
            let y = h + 12.0 + 18.0 * (i / columns) as f64;
            let room = column_w - key_w - 10.0;
            let mut size = SIZE;
            while size > MIN_SIZE && text::width(label, size, false) > room {
                size -= 0.5;
            }
            let mut shown = label.to_string();
            while text::width(&shown, size, false) > room && shown.chars().count() > 1 {
                shown.pop();
                shown = shown.trim_end_matches('…').to_string();
                shown.pop();
                shown.push('…');
            }
            match key {
                LegendKey::Shade => s.push_str(&format!(
                    "<rect x=\"{}\" y=\"{}\" width=\"28\" height=\"10\" fill=\"{color}\" fill-opacity=\"0.15\"/>",
                    c(x),
                    c(y - 9.0),
                )),
                LegendKey::Cross => s.push_str(&format!(
                    "<path d=\"M {} {} L {} {} M {} {} L {} {}\" stroke=\"{color}\" stroke-width=\"2\" fill=\"none\"/>",
                    c(x + 9.0),
                    c(y - 9.0),
                    c(x + 19.0),
                    c(y + 1.0),
                    c(x + 9.0),
                    c(y + 1.0),
                    c(x + 19.0),
                    c(y - 9.0),
                )),
                LegendKey::Limit => s.push_str(&format!(
                    "<line x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" stroke=\"{color}\" stroke-width=\"2\" stroke-dasharray=\"2 3\"/>",
                    c(x),
                    c(y - 4.0),
                    c(x + 28.0),
                    c(y - 4.0),
                )),
                LegendKey::Curve(secondary) => {
                    let style = style_of(color);
                    let dash = match DASHES[style % DASHES.len()] {
                        "" => String::new(),
                        d => format!(" stroke-dasharray=\"{d}\""),
                    };
                    let width = if *secondary { "1" } else { "2" };
                    s.push_str(&format!(
                        "<line x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" stroke=\"{color}\" stroke-width=\"{width}\"{dash}/>",
                        c(x),
                        c(y - 4.0),
                        c(x + 28.0),
                        c(y - 4.0),
                    ));
                    s.push_str(&marker(
                        MARKERS[style % MARKERS.len()],
                        x + 14.0,
                        y - 4.0,
                        color,
                        *secondary,
                    ));
                }
            }
            let size_attr = if size == SIZE {
                String::new()
            } else {
                format!(" font-size=\"{}\"", c(size))
            };
            s.push_str(&format!(
                "<text x=\"{}\" y=\"{}\"{size_attr}>{}</text>\n",
                c(x + key_w),
                c(y),
                escape(&shown)
            ));
            texts.push(text_box(
                TextRole::Legend,
                &shown,
                x + key_w,
                y,
                "start",
                size,
                false,
            ));
        }
        s.push_str("</g>\n</svg>\n");
        let layout = Layout {
            width: W,
            height,
            plot: (left, top, left + pw, top + PH),
            texts,
            unlabelled_limits: unlabelled,
        };
        (s, layout)
    }

    /// Where a limit line's label goes: the first of a few places along the line (its ends, a
    /// quarter in, the middle; above, then below it) inside the plot that overlaps no label
    /// already placed, crossing as few curve segments as possible and no other limit line.
    /// Returns its box, anchor point and anchor, or `None` when every place is taken.
    fn place_label(
        &self,
        label: &str,
        (y, xa, xb): (f64, f64, f64),
        plot: (f64, f64, f64, f64),
        data: &[Vec<(f64, f64)>],
        lines: &[(f64, f64, f64)],
        placed: &[TextBox],
    ) -> Option<(TextBox, f64, f64, &'static str)> {
        let (asc, desc) = text::ascent_descent(SIZE);
        let mut best: Option<(usize, TextBox, f64, f64, &'static str)> = None;
        let along = [
            (xb - 4.0, "end"),
            (xa + 4.0, "start"),
            (xa + (xb - xa) * 0.75, "middle"),
            (xa + (xb - xa) * 0.25, "middle"),
            (xa + (xb - xa) * 0.5, "middle"),
        ];
        for (x, anchor) in along {
            for baseline in [y - 4.0 - desc, y + 4.0 + asc] {
                let b = text_box(
                    TextRole::LimitLabel,
                    label,
                    x,
                    baseline,
                    anchor,
                    SIZE,
                    false,
                );
                let inside = b.x0 >= plot.0 + 1.0
                    && b.x1 <= plot.2 - 1.0
                    && b.y0 >= plot.1 + 1.0
                    && b.y1 <= plot.3 - 1.0;
                if !inside || placed.iter().any(|p| p.overlaps(&b)) {
                    continue;
                }
                // Another limit line through the box would read as this label's.
                if lines
                    .iter()
                    .any(|&(ly, la, lb)| ly > b.y0 && ly < b.y1 && la < b.x1 && lb > b.x0)
                {
                    continue;
                }
                let hits = data
                    .iter()
                    .map(|pts| {
                        pts.windows(2)
                            .filter(|w| segment_hits(w[0], w[1], &b))
                            .count()
                            + usize::from(pts.len() == 1 && segment_hits(pts[0], pts[0], &b))
                    })
                    .sum::<usize>();
                if best.as_ref().is_none_or(|(h, ..)| hits < *h) {
                    best = Some((hits, b, x, baseline, anchor));
                }
                if hits == 0 {
                    let (_, b, x, baseline, anchor) = best.expect("just set");
                    return Some((b, x, baseline, anchor));
                }
            }
        }
        best.map(|(_, b, x, baseline, anchor)| (b, x, baseline, anchor))
    }
}

/// A legend entry's key.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum LegendKey {
    /// A curve's line and marker (secondary: thin, hollow marker).
    Curve(bool),
    Limit,
    Shade,
    Cross,
}

/// A curve's style index (dash pattern, marker): its colour's place in the palette, i.e. its
/// design's.
fn style_of(color: &str) -> usize {
    PALETTE.iter().position(|p| *p == color).unwrap_or(0)
}

/// Reduces a long history to at most `2·buckets` points, keeping each bucket's minimum and
/// maximum in time order, so peaks survive and figures stay small.
pub fn decimate(points: &[(f64, f64)], buckets: usize) -> Vec<(f64, f64)> {
    if points.len() <= 2 * buckets || buckets == 0 {
        return points.to_vec();
    }
    let size = points.len().div_ceil(buckets);
    let mut out = Vec::with_capacity(2 * buckets);
    for chunk in points.chunks(size) {
        let (mut lo, mut hi) = (0, 0);
        for (i, p) in chunk.iter().enumerate() {
            if p.1 < chunk[lo].1 {
                lo = i;
            }
            if p.1 > chunk[hi].1 {
                hi = i;
            }
        }
        let (a, b) = if lo <= hi { (lo, hi) } else { (hi, lo) };
        out.push(chunk[a]);
        if b != a {
            out.push(chunk[b]);
        }
    }
    out
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// `(pixel, value)` of the tick labels of the x axis (`text-anchor="middle"`) or the y axis
    /// of a chart: what a reader reads the plotted coordinates through.
    pub(crate) fn ticks(doc: &roxmltree::Document, x: bool) -> Vec<(f64, f64)> {
        let labels = doc
            .descendants()
            .find(|n| n.attribute("class") == Some("tick-labels"))
            .expect("tick labels");
        labels
            .children()
            .filter(|n| n.has_tag_name("text"))
            .filter(|t| (t.attribute("text-anchor") == Some("middle")) == x)
            .map(|t| {
                let pos: f64 = t
                    .attribute(if x { "x" } else { "y" })
                    .unwrap()
                    .parse()
                    .unwrap();
                let v: f64 = t.text().unwrap().parse().unwrap();
                // y labels sit 4 px below their grid line.
                (if x { pos } else { pos - 4.0 }, v)
            })
            .collect()
    }

    /// The text of the element of class `class` (`x-label`, `y-label`), its lines joined by
    /// spaces.
    pub(crate) fn text_of(doc: &roxmltree::Document, class: &str) -> String {
        let n = doc
            .descendants()
            .find(|n| n.attribute("class") == Some(class))
            .expect("an element of that class");
        n.descendants()
            .filter(|d| d.is_text())
            .filter_map(|d| d.text())
            .collect::<Vec<_>>()
            .join(" ")
    }

    /// The `<title>` of a group.
    pub(crate) fn title(n: &roxmltree::Node) -> String {
        n.children()
            .find(|c| c.has_tag_name("title"))
            .and_then(|t| t.text())
            .unwrap_or_default()
            .to_string()
    }

    /// The y-axis ticks, [`ticks`].
    pub(crate) fn y_ticks(doc: &roxmltree::Document) -> Vec<(f64, f64)> {
        ticks(doc, false)
    }

    /// A linear map from pixels to values through the first and last of `ticks`.
    pub(crate) fn reader(ticks: &[(f64, f64)]) -> impl Fn(f64) -> f64 {
        let ((p0, v0), (p1, v1)) = (ticks[0], ticks[ticks.len() - 1]);
        move |p| v0 + (p - p0) * (v1 - v0) / (p1 - p0)
    }

    /// Nice steps are 1, 2, 2.5 or 5 times a power of ten and give 4 to 12 ticks.
    #[test]
    fn nice_ticks() {
        for &(lo, hi) in &[(0.0, 4.2), (-13.0, 807.0), (0.0012, 0.0047), (-0.3, 0.25)] {
            let (a, b, step) = axis(lo, hi);
            assert!(a <= lo && b >= hi);
            let m = step / 10f64.powf(step.log10().floor());
            assert!(
                [1.0, 2.0, 2.5, 5.0].iter().any(|x| (m - x).abs() < 1e-9),
                "{step}"
            );
            let n = ((b - a) / step).round();
            assert!((4.0..=12.0).contains(&n), "{lo} {hi}: {n}");
        }
    }

    /// Decimation keeps the global extremes and the time order.
    #[test]
    fn decimation_keeps_peaks() {
        let pts: Vec<(f64, f64)> = (0..10007)
            .map(|i| {
                (
                    i as f64,
                    ((i * 7919) % 1000) as f64 - (i == 4321) as i32 as f64 * 5000.0,
                )
            })
            .collect();
        let d = decimate(&pts, 500);
        assert!(d.len() <= 1000);
        assert!(d.windows(2).all(|w| w[0].0 < w[1].0));
        assert_eq!(
            d.iter().map(|p| p.1).fold(f64::INFINITY, f64::min),
            -5000.0 + (4321 * 7919 % 1000) as f64
        );
        assert_eq!(
            d.iter().map(|p| p.1).fold(f64::NEG_INFINITY, f64::max),
            999.0
        );
    }
}
