//! The experiment's tables and charts, rendered to text: the table of Figure 5.8 (as plain
//! text and Markdown), SVG bar charts in the style of Figures 5.5–5.8, and a case's learning
//! curve as SVG and CSV. Nothing here writes files; the command line does.

use std::fmt::Write as _;

use super::curve::{MeanCurve, MeanPoint};
use super::experiment::{Aggregate, ExperimentReport};
use crate::evaluate::Group;

const DISTANCES: [(&str, &str); 4] =
    [("random", "Random"), ("1st", "1st"), ("2nd", "2nd"), ("hand-coded", "Hand-coded")];
/// The groups' names, in [`Group::ALL`]'s order.
const GROUPS: [&str; Group::ALL.len()] = {
    let mut names = [""; Group::ALL.len()];
    let mut i = 0;
    while i < names.len() {
        names[i] = Group::ALL[i].name();
        i += 1;
    }
    names
};

fn cell(aggregate: &Aggregate, distance: &str, group: &str) -> String {
    match aggregate.scores.get(distance).and_then(|g| g.get(group)) {
        Some((mean, std)) if aggregate.n_runs > 0 => format!("{mean:.2} ± {std:.2}"),
        _ => "–".to_owned(),
    }
}

/// The table of Figure 5.8 for one aggregate, as aligned plain text.
pub fn text_table(title: &str, aggregate: &Aggregate) -> String {
    let mut out = String::new();
    let _ = writeln!(out, "{title} ({})", counted(aggregate.n_runs, "run"));
    let _ = write!(out, "{:<11}", "");
    for group in GROUPS {
        let _ = write!(out, " {group:>13}");
    }
    out.push('\n');
    for (key, label) in DISTANCES {
        let _ = write!(out, "{label:<11}");
        for group in GROUPS {
            let _ = write!(out, " {:>13}", cell(aggregate, key, group));
        }
        out.push('\n');
    }
    out
}

fn table41(aggregate: &Aggregate) -> String {
    format!(
        "mean practical experiences {:.1}, max derivations {}, max network updates {}",
        aggregate.mean_practical_experiences, aggregate.max_derivations, aggregate.max_updates
    )
}

/// The whole report as plain text, as `imitate experiment` prints it.
pub fn text(report: &ExperimentReport) -> String {
    let mut out = String::new();
    let n = report.runs.len();
    let stable = report.runs.iter().filter(|r| r.stable).count();
    let _ = writeln!(out, "reward / best reward, mean ± standard deviation over runs (the report's Figure 5.8)");
    out.push_str(&text_table("all runs", &report.all));
    out.push('\n');
    out.push_str(&text_table("stable runs", &report.stable));
    let _ = writeln!(out, "\nstable runs: {stable} of {n} (no better policy found in the last stability_window steps)");
    let _ = writeln!(out, "Table 4.1: {}", table41(&report.all));
    out.push_str(&learned_lines(report));
    let _ = writeln!(out, "wall time {:.1} s on {}", report.seconds, counted(report.threads, "thread"));
    out
}

/// What the runs learned that the table does not show: the feature-decided scenarios
/// against Hand-coded, and simple-14.
fn learned_lines(report: &ExperimentReport) -> String {
    let (met, pairs) = report.decided_pairs;
    let n = report.runs.len();
    let ambiguous = if report.ambiguous.is_empty() { "none".to_owned() } else { report.ambiguous.join(", ") };
    let mut out = String::new();
    // Another domain's catalog may have no feature-decided scenario and no simple-14.
    if pairs > 0 {
        let _ = writeln!(
            out,
            "feature-decided scenarios: the 2nd step earned at least 0.95 of Hand-coded in {met} of {pairs} (scenario, run) pairs"
        );
    }
    if let Some(learned) = report.simple_14_learned {
        let _ = writeln!(out, "simple-14 learned (the 2nd step earns its best) in {learned} of {n} runs");
    }
    let _ = writeln!(
        out,
        "runs whose 2nd step earned at least 0.95 of Hand-coded in simple, complex and new: {} of {n}",
        report.runs_near_hand_coded
    );
    let _ = writeln!(
        out,
        "ambiguous instances, left out of every score (no distance can tell their best policy from a worse one): {ambiguous}"
    );
    out
}

fn markdown_table(aggregate: &Aggregate) -> String {
    let mut out = String::from("|");
    for group in [""].iter().chain(GROUPS.iter()) {
        let _ = write!(out, " {group} |");
    }
    out.push_str("\n|");
    out.push_str(&" --- |".repeat(GROUPS.len() + 1));
    out.push('\n');
    for (key, label) in DISTANCES {
        let _ = write!(out, "| {label} |");
        for group in GROUPS {
            let _ = write!(out, " {} |", cell(aggregate, key, group));
        }
        out.push('\n');
    }
    out
}

/// `n` and the noun, singular for one: "1 run", "20 runs".
pub fn counted(n: usize, noun: &str) -> String {
    if n == 1 { format!("1 {noun}") } else { format!("{n} {noun}s") }
}

/// The report as Markdown: overall and per case, all runs and stable runs.
pub fn markdown(report: &ExperimentReport) -> String {
    let mut out = String::from("# Experiment report\n\n");
    let _ = writeln!(
        out,
        "Seed {}, {}, wall time {:.1} s on {}. Cells: reward / best reward, mean ± standard deviation.\n",
        report.seed,
        counted(report.runs.len(), "run"),
        report.seconds,
        counted(report.threads, "thread")
    );
    let stable = report.runs.iter().filter(|r| r.stable).count();
    let _ = writeln!(out, "## Overall ({})\n\n{}", counted(report.all.n_runs, "run"), markdown_table(&report.all));
    let _ = writeln!(out, "## Overall, stable runs ({stable})\n\n{}", markdown_table(&report.stable));
    let _ = writeln!(out, "Table 4.1: {}.\n", table41(&report.all));
    let _ = writeln!(out, "{}", learned_lines(report));
    for (case, (all, stable)) in &report.per_case {
        let _ = writeln!(out, "## Case {case} ({})\n\n{}", counted(all.n_runs, "run"), markdown_table(all));
        let _ = writeln!(out, "### Case {case}, stable runs ({})\n\n{}", stable.n_runs, markdown_table(stable));
    }
    out
}

/// A bar chart in the style of Figures 5.5–5.8: groups of bars per distance function, one bar
/// per task group, with standard-deviation error bars, on the report's −0.2 … 1.2 axis.
pub fn svg_chart(title: &str, aggregate: &Aggregate) -> String {
    let (width, height) = (640.0, 400.0);
    let (left, right, top, bottom) = (60.0, 20.0, 40.0, 60.0);
    let plot_w = width - left - right;
    let plot_h = height - top - bottom;
    let (y_min, y_max) = (-0.2, 1.2);
    let y = |v: f64| top + plot_h * (y_max - v.clamp(y_min, y_max)) / (y_max - y_min);
    let colours = ["#4c72b0", "#dd8452", "#55a868", "#8172b3"];
    let mut svg = svg_open(width, height, title, 22.0);
    for tick in [-0.2, 0.0, 0.2, 0.4, 0.6, 0.8, 1.0, 1.2] {
        let ty = y(tick);
        let _ =
            writeln!(svg, r##"<line x1="{left}" x2="{}" y1="{ty:.1}" y2="{ty:.1}" stroke="#ddd"/>"##, width - right);
        let _ = writeln!(svg, r#"<text x="{}" y="{:.1}" text-anchor="end">{tick:.1}</text>"#, left - 6.0, ty + 4.0);
    }
    let _ = writeln!(
        svg,
        r#"<text x="16" y="{:.1}" transform="rotate(-90 16 {:.1})" text-anchor="middle">reward / best</text>"#,
        top + plot_h / 2.0,
        top + plot_h / 2.0
    );
    let slot = plot_w / DISTANCES.len() as f64;
    let bar = slot / (GROUPS.len() as f64 + 1.5);
    for (d, (key, label)) in DISTANCES.iter().enumerate() {
        let x0 = left + slot * d as f64 + slot / 2.0 - GROUPS.len() as f64 / 2.0 * bar;
        for (g, group) in GROUPS.iter().enumerate() {
            let Some(&(mean, std)) = aggregate.scores.get(*key).and_then(|s| s.get(*group)) else { continue };
            if aggregate.n_runs == 0 {
                continue;
            }
            let x = x0 + bar * g as f64;
            let (top_y, zero_y) = (y(mean.max(0.0)), y(mean.min(0.0)));
            let _ = writeln!(
                svg,
                r#"<rect x="{x:.1}" y="{top_y:.1}" width="{:.1}" height="{:.1}" fill="{}"><title>{label} {group}: {mean:.2} ± {std:.2}</title></rect>"#,
                bar - 2.0,
                (zero_y - top_y).max(0.5),
                colours[g]
            );
            let cx = x + (bar - 2.0) / 2.0;
            let (hi, lo) = (y(mean + std), y(mean - std));
            let _ = writeln!(svg, r#"<line x1="{cx:.1}" x2="{cx:.1}" y1="{hi:.1}" y2="{lo:.1}" stroke="black"/>"#);
            for yy in [hi, lo] {
                let _ = writeln!(
                    svg,
                    r#"<line x1="{:.1}" x2="{:.1}" y1="{yy:.1}" y2="{yy:.1}" stroke="black"/>"#,
                    cx - 4.0,
                    cx + 4.0
                );
            }
        }
        let _ = writeln!(
            svg,
            r#"<text x="{:.1}" y="{:.1}" text-anchor="middle">{label}</text>"#,
            left + slot * d as f64 + slot / 2.0,
            height - bottom + 18.0
        );
    }
    for (g, group) in GROUPS.iter().enumerate() {
        let lx = left + 10.0 + 120.0 * g as f64;
        let ly = height - 16.0;
        let _ = writeln!(svg, r#"<rect x="{lx}" y="{}" width="12" height="12" fill="{}"/>"#, ly - 10.0, colours[g]);
        let _ = writeln!(svg, r#"<text x="{}" y="{ly}">{group} tasks</text>"#, lx + 16.0);
    }
    svg.push_str("</svg>\n");
    svg
}

/// A case's learning curve as CSV: one row per point of experiences.
pub fn curve_csv(curve: &MeanCurve) -> String {
    let mut out = String::from("experiences,simple_mean,simple_sd,complex_mean,complex_sd,runs_practising\n");
    for p in &curve.points {
        let _ = writeln!(
            out,
            "{},{:.4},{:.4},{:.4},{:.4},{}",
            p.experiences, p.simple.0, p.simple.1, p.complex.0, p.complex.1, p.running
        );
    }
    out
}

/// 1, 2 or 5 times a power of ten, about a fifth of `span`.
fn tick_step(span: f64) -> f64 {
    let raw = (span / 5.0).max(1.0);
    let power = 10f64.powf(raw.log10().floor());
    [1.0, 2.0, 5.0, 10.0].into_iter().map(|m| m * power).find(|&step| step >= raw).unwrap_or(10.0 * power)
}

/// One set's (mean, standard deviation) at a point of a mean curve.
type MeanOf = fn(&MeanPoint) -> (f64, f64);

/// A case's learning curve: the mean reward/best of the greedy policies on the two sets of
/// training tasks against practical experiences, a band of one standard deviation over runs
/// around each, and the (mean) start of the second phase.
pub fn svg_curve(title: &str, curve: &MeanCurve) -> String {
    let (width, height) = (720.0, 440.0);
    let (left, right, top, bottom) = (64.0, 24.0, 44.0, 56.0);
    let (plot_w, plot_h) = (width - left - right, height - top - bottom);
    let last = curve.points.last().map_or(1.0, |p| p.experiences.max(1) as f64);
    let (y_min, y_max) = (-0.2, 1.2);
    let x = |e: f64| left + plot_w * e / last;
    let y = |v: f64| top + plot_h * (y_max - v.clamp(y_min, y_max)) / (y_max - y_min);
    let mut svg = svg_open(width, height, title, 24.0);
    for (i, tick) in [-0.2, 0.0, 0.2, 0.4, 0.6, 0.8, 1.0, 1.2].into_iter().enumerate() {
        let ty = y(tick);
        // Nothing earned and the best: the two lines a reader measures against.
        let colour = if i == 1 || i == 6 { "#999" } else { "#e4e4e4" };
        let _ =
            writeln!(svg, r#"<line x1="{left}" x2="{}" y1="{ty:.1}" y2="{ty:.1}" stroke="{colour}"/>"#, width - right);
        let _ = writeln!(svg, r#"<text x="{}" y="{:.1}" text-anchor="end">{tick:.1}</text>"#, left - 6.0, ty + 4.0);
    }
    let step = tick_step(last);
    let mut tick = 0.0;
    while tick <= last + 1e-9 {
        let tx = x(tick);
        let _ = writeln!(
            svg,
            r##"<line x1="{tx:.1}" x2="{tx:.1}" y1="{}" y2="{}" stroke="#999"/>"##,
            top + plot_h,
            top + plot_h + 5.0
        );
        let _ = writeln!(svg, r#"<text x="{tx:.1}" y="{}" text-anchor="middle">{tick}</text>"#, top + plot_h + 18.0);
        tick += step;
    }
    let _ = writeln!(
        svg,
        r#"<text x="{}" y="{}" text-anchor="middle">practical experiences (executions of a policy)</text>"#,
        left + plot_w / 2.0,
        height - 12.0
    );
    let _ = writeln!(
        svg,
        r#"<text x="18" y="{0:.1}" transform="rotate(-90 18 {0:.1})" text-anchor="middle">reward / best reward of the greedy policies</text>"#,
        top + plot_h / 2.0
    );
    let boundary = x(curve.phase2_from);
    let _ = writeln!(
        svg,
        r##"<line x1="{boundary:.1}" x2="{boundary:.1}" y1="{top}" y2="{}" stroke="#444" stroke-dasharray="5 4"/>"##,
        top + plot_h
    );
    let _ = writeln!(
        svg,
        r##"<text x="{:.1}" y="{}" fill="#444">phase 2 begins (mean over runs)</text>"##,
        boundary + 5.0,
        top + 14.0
    );
    let series: [(&str, &str, MeanOf); 2] = [
        ("#4c72b0", "simple instances (phase 1's training tasks)", |p| p.simple),
        ("#dd8452", "complex families' training scenarios (phase 2's)", |p| p.complex),
    ];
    for (colour, _, value) in &series {
        let upper: Vec<String> = curve
            .points
            .iter()
            .map(|p| format!("{:.1},{:.1}", x(p.experiences as f64), y(value(p).0 + value(p).1)))
            .collect();
        let lower: Vec<String> = curve
            .points
            .iter()
            .rev()
            .map(|p| format!("{:.1},{:.1}", x(p.experiences as f64), y(value(p).0 - value(p).1)))
            .collect();
        let _ = writeln!(
            svg,
            r#"<polygon points="{} {}" fill="{colour}" fill-opacity="0.18" stroke="none"/>"#,
            upper.join(" "),
            lower.join(" ")
        );
        let line: Vec<String> =
            curve.points.iter().map(|p| format!("{:.1},{:.1}", x(p.experiences as f64), y(value(p).0))).collect();
        let _ = writeln!(
            svg,
            r#"<polyline points="{}" fill="none" stroke="{colour}" stroke-width="2.5"/>"#,
            line.join(" ")
        );
    }
    // The key sits in the lower right, where both curves have risen by the end.
    let (kx, ky) = (left + plot_w - 330.0, top + plot_h - 70.0);
    let _ = writeln!(
        svg,
        r##"<rect x="{kx}" y="{ky}" width="322" height="62" fill="white" fill-opacity="0.9" stroke="#ccc"/>"##
    );
    for (i, (colour, label, _)) in series.iter().enumerate() {
        let ly = ky + 18.0 + 18.0 * i as f64;
        let _ = writeln!(
            svg,
            r#"<line x1="{}" x2="{}" y1="{ly}" y2="{ly}" stroke="{colour}" stroke-width="2.5"/>"#,
            kx + 8.0,
            kx + 30.0
        );
        let _ = writeln!(svg, r#"<text x="{}" y="{}">{}</text>"#, kx + 36.0, ly + 4.0, escape(label));
    }
    let _ = writeln!(
        svg,
        r##"<text x="{}" y="{}" fill="#555">shaded: ± one standard deviation over {}</text>"##,
        kx + 8.0,
        ky + 56.0,
        counted(curve.runs, "run")
    );
    svg.push_str("</svg>\n");
    svg
}

/// An SVG document's opening: its size, a white background and the title centred at
/// `title_y`. The caller closes it with `</svg>`.
fn svg_open(width: f64, height: f64, title: &str, title_y: f64) -> String {
    let mut svg = String::new();
    let _ = writeln!(
        svg,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" viewBox="0 0 {width} {height}" font-family="sans-serif" font-size="12">"#
    );
    let _ = writeln!(svg, r#"<rect width="100%" height="100%" fill="white"/>"#);
    let _ = writeln!(
        svg,
        r#"<text x="{}" y="{title_y}" text-anchor="middle" font-size="14">{}</text>"#,
        width / 2.0,
        escape(title)
    );
    svg
}

fn escape(text: &str) -> String {
    text.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;")
}
