//! `--json`: every grasp in the schema `pingrip/grasps@1`, which other tools read.
//!
//! Field names are fixed by the schema; fields may be added, never renamed. Lengths are
//! mm (grid units × pitch), angles radians, `normal` and `contact` in the mesh frame.
//! The grasps are serialised one by one straight into the writer (no copy of the set).
//! With `--best N` the list holds the N best, best first, each with its `scores` and
//! its region's `delta0` and `delta_star` (mm, `null` when δ* is not finite); `id`
//! stays the grasp's position in the whole enumeration.

use std::io::{self, Write};

use pingrip_planner::rank::Scores;
use pingrip_planner::{BottomSummary, Rejections};
use pingrip_planner::{Grasp, GraspSet, Gripper};
use serde::Serialize;
use serde::ser::Serializer;

use crate::ranking::Ranking;

/// The schema name and version written in every document.
pub const SCHEMA: &str = "pingrip/grasps@1";

/// The whole document.
#[derive(Debug, Serialize)]
pub struct GraspsDoc<'a> {
    /// Always [`SCHEMA`].
    pub schema: &'static str,
    /// Always `"mm"`.
    pub units: &'static str,
    /// The part's name (its file name). Extra field.
    pub part: &'a str,
    /// True when the physical checks were skipped (`--paper`). Extra field.
    pub paper: bool,
    /// The gripper the grasps are for.
    pub gripper: GripperJson,
    /// Counts.
    pub summary: SummaryJson,
    /// Every Lemma-1 grasp, `id` = position in this list (the N best with `--best`).
    #[serde(serialize_with = "grasps_seq")]
    pub grasps: GraspsSeq<'a>,
}

/// The gripper parameters of the schema (plus the jaw range, an extra field).
#[derive(Debug, Serialize)]
pub struct GripperJson {
    /// K.
    pub grid: u32,
    /// Pin pitch (mm).
    pub pitch: f64,
    /// Pin radius (mm).
    pub pin_radius: f64,
    /// H.
    pub height_levels: u32,
    /// Extension per level (mm).
    pub height_step: f64,
    /// Smallest jaw separation (mm). Extra field.
    pub jaw_min: f64,
    /// Largest jaw separation (mm). Extra field.
    pub jaw_max: f64,
}

/// Totals and per-bottom counts.
#[derive(Debug, Serialize)]
pub struct SummaryJson {
    /// Lemma-1 grasps (= `grasps.len()`).
    pub grasps: u64,
    /// Distinct prototypes over all bottoms.
    pub prototypes: u64,
    /// Grasps passing the physical checks.
    pub feasible_grasps: u64,
    /// One entry per bottom support.
    pub per_bottom: Vec<BottomJson>,
    /// `null`, or which limit ended the run early and how much of it was done (the
    /// grasps and counts are then those of the finished work units).
    pub partial: Option<pingrip_planner::Partial>,
}

/// Counts of one bottom support.
#[derive(Debug, Serialize)]
pub struct BottomJson {
    /// Bottom (hull facet) index.
    pub bottom: u32,
    /// `face`, `edge_vertex` or `three_vertex`.
    pub kind: &'static str,
    /// Outward unit normal, mesh frame.
    pub normal: [f64; 3],
    /// Lemma-1 grasps on this bottom.
    pub grasps: u64,
    /// Distinct prototypes on this bottom.
    pub prototypes: u64,
    /// Feasible grasps on this bottom. Extra field.
    pub feasible_grasps: u64,
    /// Candidates examined per pruning.
    pub candidates: CandidatesJson,
    /// Why face triples and candidates gave no grasp, counted. Extra field.
    pub rejections: Rejections,
}

/// The paper's N, S, P+S.
#[derive(Debug, Serialize)]
pub struct CandidatesJson {
    /// No pruning.
    pub none: u64,
    /// Shell pruning.
    pub shell: u64,
    /// Projection + shell pruning.
    pub projection_shell: u64,
}

/// One grasp.
#[derive(Debug, Serialize)]
pub struct GraspJson {
    /// Position in `grasps`.
    pub id: usize,
    /// Bottom index.
    pub bottom: u32,
    /// The three pins, in increasing face index.
    pub pins: [PinJson; 3],
    /// Jaw separation for the normalised heights `h` (mm).
    pub jaw: f64,
    /// Object pose in the gripper frame.
    pub pose: PoseJson,
    /// Passes the physical checks (always true with `--paper`).
    pub feasible: bool,
    /// The first failed check, when not feasible.
    pub infeasible_reason: Option<String>,
    /// Absolute placement with the most clearance. Extra field.
    pub execution: ExecutionJson,
    /// δ0 and δ* of the grasp's maximal ICS, when they were computed. Extra fields.
    #[serde(flatten)]
    pub region: Option<RegionJson>,
    /// The ranking scores, with `--best`. Extra field.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub scores: Option<Scores>,
}

/// The jaw separations of a grasp's maximal inescapable region (mm).
#[derive(Debug, Clone, Copy, Serialize)]
pub struct RegionJson {
    /// δ0, the immobilizing separation (normalised heights).
    pub delta0: f64,
    /// δ*, the largest separation that still imprisons the part; `null` when infinite.
    pub delta_star: Option<f64>,
}

impl RegionJson {
    /// From grid units to mm.
    pub fn new(delta0: f64, delta_star: f64, pitch: f64) -> Self {
        RegionJson {
            delta0: delta0 * pitch,
            delta_star: delta_star.is_finite().then_some(delta_star * pitch),
        }
    }
}

/// One pin of a grasp.
#[derive(Debug, Serialize)]
pub struct PinJson {
    /// Grid column, prototype normalised (min q = 0).
    pub q: i32,
    /// Grid row, prototype normalised (min r = 0).
    pub r: i32,
    /// Extension in levels, normalised (min h = 0).
    pub h: i32,
    /// Face of the part it touches.
    pub face: u32,
    /// Contact point on the part, mesh frame (mm).
    pub contact: [f64; 3],
}

/// Object pose: `X = Rot_z(theta)·p + (x, y, 0)`, prototype normalised.
#[derive(Debug, Serialize)]
pub struct PoseJson {
    /// mm.
    pub x: f64,
    /// mm.
    pub y: f64,
    /// Radians.
    pub theta: f64,
}

/// How the grasp is executed: heights `h + height_offset`, jaw at `jaw` mm.
#[derive(Debug, Serialize)]
pub struct ExecutionJson {
    /// Levels added to every `h`.
    pub height_offset: i32,
    /// Jaw separation with the absolute heights (mm).
    pub jaw: f64,
}

/// The grasps, serialised lazily.
#[derive(Debug, Clone, Copy)]
pub struct GraspsSeq<'a> {
    grasps: &'a [Grasp],
    pitch: f64,
    ranking: Option<&'a Ranking>,
}

fn grasps_seq<S: Serializer>(seq: &GraspsSeq<'_>, s: S) -> Result<S::Ok, S::Error> {
    match seq.ranking {
        None => s.collect_seq(
            seq.grasps
                .iter()
                .enumerate()
                .map(|(id, g)| GraspJson::new(id, g, seq.pitch)),
        ),
        Some(r) => s.collect_seq(r.best.iter().map(|b| {
            let mut j = GraspJson::new(b.id, &seq.grasps[b.id], seq.pitch);
            j.region = Some(RegionJson::new(b.delta0, b.delta_star, seq.pitch));
            j.scores = Some(b.scores);
            j
        })),
    }
}

impl GraspJson {
    /// Converts a planner grasp (grid units) to the schema (mm).
    pub fn new(id: usize, g: &Grasp, pitch: f64) -> Self {
        GraspJson {
            id,
            bottom: g.bottom,
            pins: g.pins.map(|p| PinJson {
                q: p.q,
                r: p.r,
                h: p.h,
                face: p.face,
                contact: p.contact,
            }),
            jaw: g.delta * pitch,
            pose: PoseJson {
                x: g.x * pitch,
                y: g.y * pitch,
                theta: g.theta,
            },
            feasible: g.feasible(),
            infeasible_reason: (!g.feasible()).then(|| g.feasibility.reason.to_string()),
            execution: ExecutionJson {
                height_offset: g.feasibility.height_offset,
                jaw: g.feasibility.jaw_mm,
            },
            region: None,
            scores: None,
        }
    }
}

impl GripperJson {
    /// The gripper's parameters as written in the schema.
    pub fn new(gripper: &Gripper) -> Self {
        GripperJson {
            grid: gripper.grid,
            pitch: gripper.pitch,
            pin_radius: gripper.pin_radius,
            height_levels: gripper.height_levels,
            height_step: gripper.height_step,
            jaw_min: gripper.jaw_min,
            jaw_max: gripper.jaw_max,
        }
    }
}

impl BottomJson {
    fn new(b: &BottomSummary) -> Self {
        BottomJson {
            bottom: b.bottom,
            kind: b.kind.as_str(),
            normal: b.normal,
            grasps: b.grasps,
            prototypes: b.prototypes,
            feasible_grasps: b.feasible_grasps,
            candidates: CandidatesJson {
                none: b.candidates.none,
                shell: b.candidates.shell,
                projection_shell: b.candidates.projection_shell,
            },
            rejections: b.rejections,
        }
    }
}

impl<'a> GraspsDoc<'a> {
    /// The document for `set`, enumerated for `gripper` (`paper`: checks skipped);
    /// with a `ranking`, its grasps only.
    pub fn new(
        part: &'a str,
        gripper: &Gripper,
        set: &'a GraspSet,
        paper: bool,
        ranking: Option<&'a Ranking>,
    ) -> Self {
        GraspsDoc {
            schema: SCHEMA,
            units: "mm",
            part,
            paper,
            gripper: GripperJson::new(gripper),
            summary: SummaryJson {
                grasps: set.grasps.len() as u64,
                prototypes: set.prototypes() as u64,
                feasible_grasps: set.feasible() as u64,
                per_bottom: set.per_bottom.iter().map(BottomJson::new).collect(),
                partial: set.partial,
            },
            grasps: GraspsSeq {
                grasps: &set.grasps,
                pitch: gripper.pitch,
                ranking,
            },
        }
    }

    /// Writes the document and a final newline to `out` (buffer it), then flushes.
    pub fn write(&self, mut out: impl Write) -> io::Result<()> {
        serde_json::to_writer(&mut out, self).map_err(io::Error::from)?;
        out.write_all(b"\n")?;
        out.flush()
    }
}
