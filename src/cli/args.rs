//! The command line as clap reads it: commands, their flags, and the parsers that turn a
//! flag's text into a value or an error that says what is wrong with it.

use clap::{Parser, Subcommand, ValueEnum};
use rayscope::limits;
use std::path::PathBuf;

/// A step-through ray debugger: renders scenes and explains any pixel's colour.
#[derive(Parser, Debug)]
#[command(name = "rayscope", version, about, long_about = None)]
pub(super) struct Cli {
    #[command(subcommand)]
    pub(super) command: Option<Command>,
}

#[derive(Subcommand, Debug)]
pub(super) enum Command {
    /// Open the debugger window (the default when no command is given).
    App {
        /// Scene file (JSON); the built-in default scene if omitted.
        scene: Option<PathBuf>,
        /// Open this lesson (a file, or a name such as `05-refraction` or `refraction`).
        #[arg(long, value_name = "LESSON", conflicts_with = "present")]
        lesson: Option<PathBuf>,
        /// Open this lesson in presenter mode: full screen, large type, details hidden.
        /// Keys: PageDown/PageUp, arrows and Space move; A shows the answer; B blanks the
        /// screen; F toggles full screen; Esc leaves presenter mode.
        #[arg(long, value_name = "LESSON")]
        present: Option<PathBuf>,
    },
    /// Render a scene to a PNG (sRGB).
    Render {
        /// Scene file (JSON); the built-in default scene if omitted.
        scene: Option<PathBuf>,
        /// Output PNG (`-`: standard output).
        #[arg(short, long, default_value = "render.png")]
        output: PathBuf,
        #[command(flatten)]
        overrides: Overrides,
        /// Worker threads (default: all cores).
        #[arg(long, allow_negative_numbers = true, value_parser = whole::<usize>)]
        threads: Option<usize>,
        /// Instead of the image, what each pixel's rays cost in the acceleration structure,
        /// in false colour with a colour bar.
        #[arg(long, value_enum)]
        heatmap: Option<HeatmapArg>,
    },
    /// Trace one pixel and print its ray tree.
    Trace {
        /// Scene file (JSON); the built-in default scene if omitted.
        scene: Option<PathBuf>,
        /// The pixel, as X,Y from the top-left corner.
        #[arg(long, allow_hyphen_values = true, value_parser = parse_pixel)]
        pixel: (u32, u32),
        /// Output format.
        #[arg(long, value_enum, default_value_t = Format::Text)]
        format: Format,
        /// The sample whose tree is shown in full (all samples are summarised).
        #[arg(long, allow_negative_numbers = true, value_parser = whole::<usize>, default_value_t = 0)]
        sample: usize,
        /// Write to this file instead of standard output (`-`: standard output).
        #[arg(short, long, default_value = "-")]
        output: PathBuf,
        #[command(flatten)]
        overrides: Overrides,
    },
    /// Draw the 2D cross-section of a pixel's ray tree, one step or every step.
    Diagram {
        /// Scene file (JSON); the built-in default scene if omitted.
        scene: Option<PathBuf>,
        #[command(flatten)]
        request: DiagramArgs,
        /// Output PNG (with --all-steps, the pattern for the step files; `-`: standard output).
        #[arg(short, long, default_value = "diagram.png")]
        output: PathBuf,
        #[command(flatten)]
        overrides: Overrides,
    },
    /// Validate a scene file and summarise what it holds.
    Check {
        /// Scene file (JSON).
        scene: PathBuf,
    },
    /// Print a JSON Schema: of scene files (for editors; see README "Scenes") or of
    /// `trace --format json`.
    Schema {
        /// Which schema.
        #[arg(value_enum)]
        which: SchemaArg,
    },
    /// Measure rays per second for scenes, on one thread and on all threads.
    Bench {
        /// Scene files (default: the shipped one-sample scenes, or with --spp the shipped
        /// sampled ones).
        scenes: Vec<PathBuf>,
        /// Image width. Every scene is measured at --width × --height, whatever its own
        /// size and aspect ratio, so that their figures compare (unlike render, the other
        /// side does not follow the scene's aspect ratio).
        #[arg(long, allow_negative_numbers = true, value_parser = whole::<u32>, default_value_t = 1024)]
        width: u32,
        /// Image height (see --width).
        #[arg(long, allow_negative_numbers = true, value_parser = whole::<u32>, default_value_t = 768)]
        height: u32,
        /// Timed runs per measurement (the median is reported).
        #[arg(long, allow_negative_numbers = true, value_parser = whole::<usize>, default_value_t = 5)]
        runs: usize,
        /// Samples per pixel for every scene; also reports how time grows with it.
        #[arg(long, allow_negative_numbers = true, value_parser = whole::<u32>)]
        spp: Option<u32>,
        /// Compare acceleration structures instead (`all`, or a list such as `none,bvh,grid`):
        /// Mrays/s on 1 and all threads, build time, memory and tests per ray for each, with
        /// the speed relative to `bvh` measured in the same run (default scenes: rtiow-final
        /// and bunny).
        #[arg(long, value_name = "LIST", value_parser = parse_accel_list)]
        accel: Option<AccelList>,
        /// With --accel: also sphere clouds of 10, 100, … up to MAX spheres at a fixed
        /// density (the plain loop and boxes stop at 1000).
        #[arg(long, allow_negative_numbers = true, value_parser = whole::<usize>, value_name = "MAX", requires = "accel")]
        clouds: Option<usize>,
        /// With --clouds: draw time per ray against object count to this PNG or SVG.
        #[arg(long, value_name = "FILE", requires = "clouds")]
        chart: Option<PathBuf>,
    },
    /// Speed against accuracy: render a reference, then each method of the varied axis at
    /// each sample count; write study.csv, study.json, chart.png and chart.svg (RMSE against
    /// time, log–log, with fitted slopes, guide lines and the Pareto front) and an error
    /// image per configuration.
    Study {
        /// Scene file (JSON).
        scene: PathBuf,
        /// What to compare: `sampler=regular,random,stratified,sobol`, `accel=bvh,wide`,
        /// `max_depth=1,2,5`, `cutoff=0,0.01,0.1`, `tolerance=off,0.01,0.005` (adaptive
        /// sampling against uniform; each --spp is then the pixels' sample limit),
        /// `light_samples=1,4,16` or `glossy_samples=1,4,16` (rays per hit).
        #[arg(long, default_value = "sampler=random,stratified,sobol")]
        vary: String,
        /// Samples per pixel to measure each method at.
        #[arg(long, value_delimiter = ',', allow_negative_numbers = true, value_parser = whole::<u32>, default_value = "1,4,16,64")]
        spp: Vec<u32>,
        /// Timed renders per configuration (the median is kept).
        #[arg(long, allow_negative_numbers = true, value_parser = whole::<u32>, default_value_t = 3)]
        runs: u32,
        /// Samples per pixel of the reference (default: 16 times the largest --spp, at
        /// least 1024); it is cached in the output folder by scene content.
        #[arg(long, allow_negative_numbers = true, value_parser = whole::<u32>)]
        reference_spp: Option<u32>,
        /// Image width (the height follows the aspect ratio unless given too).
        #[arg(long, allow_negative_numbers = true, value_parser = whole::<u32>)]
        width: Option<u32>,
        /// Image height.
        #[arg(long, allow_negative_numbers = true, value_parser = whole::<u32>)]
        height: Option<u32>,
        /// Worker threads (default: all cores).
        #[arg(long, allow_negative_numbers = true, value_parser = whole::<usize>)]
        threads: Option<usize>,
        /// Instead: the stability sweep. The scene is rendered at scales from 1e-6 to 1e6
        /// with the robust ray offset and the naive ones (none, epsilon, normal-epsilon) and
        /// the naive sphere roots, counting wrong pixels and self-intersections, then swept
        /// over grazing angles; writes stability.csv, stability.json, stability.png/svg,
        /// grazing.png/svg and images/ (each method's render at 1e-5, 1 and 1e5).
        #[arg(long, conflicts_with_all = ["vary", "spp", "runs", "reference_spp"])]
        stability: bool,
        /// The output folder.
        #[arg(short, long, default_value = "study")]
        output: PathBuf,
    },
    /// Lessons (lessons/NN-topic.md): print one step by step, list them, check that every step
    /// still resolves, or export one as slides.
    Lesson {
        /// A lesson (a file, or a name such as `05-refraction` or `refraction` found in
        /// lessons/): print every step resolved (its event, narration with the numbers
        /// filled, question and answer), or with --export write it as slides.
        #[arg(conflicts_with_all = ["list", "check"])]
        lesson: Option<PathBuf>,
        /// Write the lesson as slides to this folder: step-NN.png (1920x1080: render,
        /// diagram, narration) and a self-contained index.html deck.
        #[arg(long, value_name = "DIR", requires = "lesson", conflicts_with_all = ["list", "check"])]
        export: Option<PathBuf>,
        /// List the lessons of a folder: file, title, number of steps.
        #[arg(long, value_name = "DIR", num_args = 0..=1, default_missing_value = "lessons", conflicts_with = "check")]
        list: Option<PathBuf>,
        /// Trace every step of every lesson (a folder or one file) and resolve every anchor
        /// and placeholder; exit 1 listing every problem.
        #[arg(long, value_name = "DIR|FILE", num_args = 0..=1, default_missing_value = "lessons")]
        check: Option<PathBuf>,
        /// The folder scene names resolve from (default: the parent of the lesson's folder).
        #[arg(long, value_name = "DIR")]
        root: Option<PathBuf>,
    },
}

/// What `rayscope diagram` draws.
#[derive(clap::Args, Debug, Clone, Copy)]
pub struct DiagramArgs {
    /// The pixel, as X,Y from the top-left corner.
    #[arg(long, allow_hyphen_values = true, value_parser = parse_pixel)]
    pub pixel: (u32, u32),
    /// Draw the state after this many events (default: the last step, the whole tree).
    #[arg(long, allow_negative_numbers = true, value_parser = whole::<usize>, conflicts_with = "all_steps")]
    pub step: Option<usize>,
    /// The sample of the pixel to draw.
    #[arg(long, allow_negative_numbers = true, value_parser = whole::<usize>, default_value_t = 0)]
    pub sample: usize,
    /// Write every step: OUT-000.png, OUT-001.png, ...
    #[arg(long)]
    pub all_steps: bool,
    /// With --all-steps, also write the steps as an animated GIF, OUT.gif.
    #[arg(long, requires = "all_steps")]
    pub gif: bool,
    /// The cross-section plane.
    #[arg(long, value_enum, default_value_t = PlaneArg::Incidence)]
    pub plane: PlaneArg,
    /// Diagram size, WxH (with --side-by-side, the diagram's part: the render is added at
    /// the same height, so the image is wider).
    #[arg(long, value_parser = parse_size, default_value = "1280x800")]
    pub size: (u32, u32),
    /// Put the 3D render, with the pixel marked, to the left of the diagram (at the
    /// diagram's height, keeping the render's aspect ratio).
    #[arg(long)]
    pub side_by_side: bool,
    /// Frame the whole scene, not just what the rays meet.
    #[arg(long)]
    pub whole_scene: bool,
    /// What the view frames: the whole tree, or what the step is about (its ray, where it
    /// came from and what it met).
    #[arg(long, value_enum, default_value_t = FrameArg::Tree)]
    pub frame: FrameArg,
    /// How much legend to draw.
    #[arg(long, value_enum, default_value_t = LegendArg::Full)]
    pub legend: LegendArg,
    /// Draw the boxes (or grid cells) the query of this ray visited, in order, cut by the
    /// plane: the acceleration structure as the ray met it.
    #[arg(long, allow_negative_numbers = true, value_parser = whole::<usize>, value_name = "RAY")]
    pub structure: Option<usize>,
}

/// What `rayscope schema` prints.
#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum SchemaArg {
    /// The scene format (`docs/scene.schema.json`).
    Scene,
    /// The JSON of `rayscope trace --format json` (`docs/trace.schema.json`).
    Trace,
}

/// `--frame`.
#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum FrameArg {
    /// Every ray of the tree, the same at every step.
    Tree,
    /// What the current step is about.
    Step,
}

impl From<FrameArg> for rayscope::diagram::Framing {
    fn from(f: FrameArg) -> Self {
        match f {
            FrameArg::Tree => rayscope::diagram::Framing::Tree,
            FrameArg::Step => rayscope::diagram::Framing::Step,
        }
    }
}

/// `--legend`.
#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum LegendArg {
    /// Every ray colour, the plane, the objects it misses.
    Full,
    /// One row: the ray kinds drawn and the step.
    Compact,
    /// No legend.
    None,
}

impl From<LegendArg> for rayscope::diagram::LegendMode {
    fn from(l: LegendArg) -> Self {
        match l {
            LegendArg::Full => rayscope::diagram::LegendMode::Full,
            LegendArg::Compact => rayscope::diagram::LegendMode::Compact,
            LegendArg::None => rayscope::diagram::LegendMode::Hidden,
        }
    }
}

/// Settings that override the scene file.
#[derive(clap::Args, Debug, Clone, Copy, Default)]
pub(super) struct Overrides {
    /// Image width (the height follows the aspect ratio unless given too).
    #[arg(long, allow_negative_numbers = true, value_parser = whole::<u32>)]
    pub(super) width: Option<u32>,
    /// Image height.
    #[arg(long, allow_negative_numbers = true, value_parser = whole::<u32>)]
    pub(super) height: Option<u32>,
    /// Maximum recursion depth (0: ray casting).
    #[arg(long, allow_negative_numbers = true, value_parser = whole::<u32>)]
    pub(super) max_depth: Option<u32>,
    /// Samples per pixel (anti-aliasing and the distributed effects).
    #[arg(long, allow_negative_numbers = true, value_parser = whole::<u32>)]
    pub(super) spp: Option<u32>,
    /// Where the samples go in the pixel.
    #[arg(long, value_enum)]
    pub(super) sampler: Option<SamplerArg>,
    /// The acceleration structure (the image is the same with every one).
    #[arg(long, value_enum)]
    pub(super) accel: Option<AccelArg>,
    /// How secondary rays leave their surface: `robust` (the default), or for teaching
    /// `none`, `epsilon:<e>` (a fixed distance along the ray) or `normal-epsilon:<e>`.
    #[arg(long, value_parser = parse_offset, value_name = "METHOD")]
    pub(super) offset: Option<rayscope::geometry::Offset>,
    /// Sphere roots: `stable` (the default) or `naive` (the textbook formula, for teaching).
    #[arg(long, value_enum)]
    pub(super) sphere: Option<SphereArg>,
    /// Triangle test: `watertight` (the default) or `moller-trumbore` (for teaching).
    #[arg(long, value_enum)]
    pub(super) triangle: Option<TriangleArg>,
    /// Adaptive sampling: a pixel stops taking samples once the standard error of its mean
    /// is at most this (linear colour, e.g. 0.005), or at --spp; `off` takes every sample.
    #[arg(long, allow_negative_numbers = true, value_parser = parse_tolerance, value_name = "T|off")]
    pub(super) tolerance: Option<Tolerance>,
    /// Shadow rays to each area light from every hit (default: the scene's, else 1).
    #[arg(long, allow_negative_numbers = true, value_parser = whole::<u32>, value_name = "N")]
    pub(super) light_samples: Option<u32>,
    /// Reflected rays from every glossy hit (default: the scene's, else 1).
    #[arg(long, allow_negative_numbers = true, value_parser = whole::<u32>, value_name = "N")]
    pub(super) glossy_samples: Option<u32>,
}

/// `--tolerance`: a tolerance, or `off`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Tolerance(pub(super) Option<f64>);

pub(super) fn parse_tolerance(text: &str) -> Result<Tolerance, String> {
    if text.trim() == "off" {
        return Ok(Tolerance(None));
    }
    let t: f64 =
        text.trim().parse().map_err(|_| format!("`{text}`: expected a number such as 0.005, or off"))?;
    limits::tolerance(t).map(|t| Tolerance(Some(t)))
}

/// `--sphere`.
#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum SphereArg {
    /// The stable quadratic.
    Stable,
    /// The textbook quadratic.
    Naive,
}

/// `--triangle`.
#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum TriangleArg {
    /// The watertight test.
    Watertight,
    /// Möller–Trumbore.
    MollerTrumbore,
}

pub(super) fn parse_offset(text: &str) -> Result<rayscope::geometry::Offset, String> {
    rayscope::geometry::Offset::parse(text)
}

/// The whole list given to `bench --accel`: structures by their `--accel` names, or `all`
/// for every one, parsed at once so that an empty item (`bvh,`) is named as such rather
/// than as a missing value. Each structure appears once, in the order first given.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct AccelList(pub(super) Vec<rayscope::accel::AccelKind>);

pub(super) fn parse_accel_list(text: &str) -> Result<AccelList, String> {
    use rayscope::accel::AccelKind;
    let names = || {
        let each = AccelArg::value_variants()
            .iter()
            .filter_map(|v| v.to_possible_value().map(|p| p.get_name().to_owned()));
        std::iter::once("all".to_owned()).chain(each).collect::<Vec<_>>().join(", ")
    };
    let items: Vec<&str> = text.split(',').collect();
    let mut list: Vec<AccelKind> = Vec::new();
    for (n, item) in items.iter().enumerate() {
        let item = item.trim();
        if item.is_empty() {
            return Err(format!(
                "item {} of {} is empty; give structures separated by commas, such as bvh,wide (one of: {})",
                n + 1,
                items.len(),
                names()
            ));
        }
        let kinds: Vec<AccelKind> = if item.eq_ignore_ascii_case("all") {
            AccelKind::ALL.to_vec()
        } else {
            match AccelArg::from_str(item, true) {
                Ok(a) => vec![a.into()],
                Err(_) => {
                    return Err(format!(
                        "'{}' is not a structure (one of: {})",
                        rayscope::limits::escaped(item),
                        names()
                    ));
                }
            }
        };
        for k in kinds {
            if !list.contains(&k) {
                list.push(k);
            }
        }
    }
    Ok(AccelList(list))
}

/// `--heatmap`.
#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum HeatmapArg {
    /// Box and primitive tests together.
    Tests,
    /// Bounding-box tests.
    Boxes,
    /// Primitive tests.
    Primitives,
    /// Samples taken: where adaptive sampling (`settings.tolerance`) sent them.
    Samples,
}

impl From<HeatmapArg> for rayscope::heatmap::Metric {
    fn from(h: HeatmapArg) -> Self {
        match h {
            HeatmapArg::Tests => rayscope::heatmap::Metric::Tests,
            HeatmapArg::Boxes => rayscope::heatmap::Metric::Boxes,
            HeatmapArg::Primitives => rayscope::heatmap::Metric::Primitives,
            HeatmapArg::Samples => rayscope::heatmap::Metric::Samples,
        }
    }
}

/// `--accel`.
#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum AccelArg {
    /// Test every object (the lecture's baseline).
    None,
    /// Test each object's bounding box first.
    Boxes,
    /// A bounding volume hierarchy (binary, surface area heuristic).
    Bvh,
    /// A uniform grid walked cell by cell (3D DDA).
    Grid,
    /// The hierarchy with four children per node and f32 boxes (the fast one).
    Wide,
    /// What the scene needs: no structure for a few objects, the wide hierarchy for many.
    Auto,
}

impl From<AccelArg> for rayscope::accel::AccelKind {
    fn from(a: AccelArg) -> Self {
        use rayscope::accel::AccelKind;
        match a {
            AccelArg::None => AccelKind::None,
            AccelArg::Boxes => AccelKind::Boxes,
            AccelArg::Bvh => AccelKind::Bvh,
            AccelArg::Grid => AccelKind::Grid,
            AccelArg::Wide => AccelKind::Wide,
            AccelArg::Auto => AccelKind::Auto,
        }
    }
}

#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum SamplerArg {
    /// A regular grid.
    Regular,
    /// Uniformly random.
    Random,
    /// Jittered: one random sample in each cell of a grid.
    Stratified,
    /// Owen-scrambled Sobol points (low discrepancy).
    Sobol,
}

#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Format {
    /// An indented tree to read in a terminal.
    Text,
    /// The documented JSON schema (docs/trace-format.md).
    Json,
}

#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum PlaneArg {
    /// The plane of incidence at the first hit (eye, primary ray, normal).
    Incidence,
    /// The camera's horizontal plane through the primary ray.
    Horizontal,
    /// The camera's vertical plane through the primary ray.
    Vertical,
}

impl From<PlaneArg> for rayscope::diagram::PlaneChoice {
    fn from(p: PlaneArg) -> Self {
        match p {
            PlaneArg::Incidence => rayscope::diagram::PlaneChoice::Incidence,
            PlaneArg::Horizontal => rayscope::diagram::PlaneChoice::Horizontal,
            PlaneArg::Vertical => rayscope::diagram::PlaneChoice::Vertical,
        }
    }
}

pub(super) fn parse_size(s: &str) -> Result<(u32, u32), String> {
    let (w, h) =
        s.split_once(['x', 'X']).ok_or_else(|| format!("expected WxH (for example 1280x800), got `{s}`"))?;
    if h.contains(['x', 'X']) {
        return Err(format!(
            "expected two sizes, WxH (for example 1280x800), got `{}`",
            rayscope::limits::escaped(s)
        ));
    }
    let n = |v: &str| whole::<u32>(v).map_err(|why| format!("{why} (a size in pixels)"));
    Ok((n(w)?, n(h)?))
}

/// A whole number given to a flag. Rust's own parse errors ("invalid digit found in
/// string") say nothing to a user; this names what is wrong with the text.
pub(super) fn whole<T>(text: &str) -> Result<T, String>
where
    T: std::str::FromStr,
{
    let t = text.trim();
    if let Ok(n) = t.parse::<T>() {
        return Ok(n);
    }
    let number = t.parse::<f64>().ok().filter(|x| x.is_finite());
    Err(match number {
        _ if t.is_empty() => "expected a whole number, got nothing".to_string(),
        Some(x) if x < 0.0 => format!("`{t}` is negative: expected a whole number, 0 or more"),
        Some(x) if x.fract() != 0.0 => format!("`{t}` has a fraction: expected a whole number"),
        Some(_) if t.bytes().all(|b| b.is_ascii_digit()) => {
            format!("`{t}` is too large for a whole number here")
        }
        Some(_) => format!("`{t}` is not written as a whole number (digits only, such as 4)"),
        None => format!("`{}` is not a number: expected a whole number", rayscope::limits::escaped(t)),
    })
}

pub(super) fn parse_pixel(s: &str) -> Result<(u32, u32), String> {
    let shown = rayscope::limits::escaped(s);
    let (x, y) =
        s.split_once(',').ok_or_else(|| format!("expected X,Y (for example 320,240), got `{shown}`"))?;
    if y.contains(',') {
        return Err(format!(
            "expected two numbers, X,Y (for example 320,240), got {} in `{shown}`",
            s.split(',').count()
        ));
    }
    let n = |v: &str| whole::<u32>(v).map_err(|why| format!("{why} (pixel coordinates count from 0)"));
    Ok((n(x)?, n(y)?))
}

impl Command {
    /// Whether the command may render in parallel (all but `check` and `schema`, which
    /// only read).
    pub(super) fn renders(&self) -> bool {
        !matches!(self, Command::Check { .. } | Command::Schema { .. })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rayscope::accel::AccelKind;

    #[test]
    fn an_accel_list_names_each_structure_once_in_the_order_first_given() {
        let AccelList(all) = parse_accel_list("all").unwrap();
        assert_eq!(all, AccelKind::ALL.to_vec());
        let AccelList(list) = parse_accel_list("wide, BVH,all,bvh").unwrap();
        assert_eq!(&list[..2], &[AccelKind::Wide, AccelKind::Bvh]);
        assert_eq!(list.len(), AccelKind::ALL.len(), "{list:?}");
        assert!(AccelKind::ALL.iter().all(|k| list.contains(k)), "{list:?}");
        let empty = parse_accel_list("bvh,,wide").unwrap_err();
        assert!(empty.starts_with("item 2 of 3 is empty"), "{empty}");
        let unknown = parse_accel_list("bvh,quad").unwrap_err();
        assert!(
            unknown
                .starts_with("'quad' is not a structure (one of: all, none, boxes, bvh, grid, wide, auto)"),
            "{unknown}"
        );
    }
}
