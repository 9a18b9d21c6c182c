//! The SVG of a [`GraspScene`]: the top view on the left, the side view on the right.
//!
//! Both panels map millimetres one to one (1 SVG unit = 1 mm, also the width and
//! height), y up, with the origin of
//! the top view at pin (0, 0) and of the side view at X = 0 on the bottom plate. Drawn
//! elements carry classes (`pin`, `part`, `contact`, `support`, `cop`, `shaft`, `plate`)
//! and their numbers as `data-` attributes.

use crate::scene::GraspScene;
use svg::Document;
use svg::node::element::{Circle, Group, Line, Polygon, Rectangle, Text};

/// Space around each panel (mm).
pub const PANEL_MARGIN: f64 = 12.0;

fn points(pts: &[[f64; 2]]) -> String {
    pts.iter()
        .map(|p| format!("{:.4},{:.4}", p[0], -p[1]))
        .collect::<Vec<_>>()
        .join(" ")
}

fn label(x: f64, y: f64, size: f64, text: impl Into<String>) -> Text {
    Text::new(text.into())
        .set("x", x)
        .set("y", -y)
        .set("font-size", size)
        .set("font-family", "sans-serif")
}

/// The panels' extent: (min x, max x, min y, max y) of the top view and the side view.
fn bounds(pts: impl Iterator<Item = [f64; 2]>) -> [f64; 4] {
    pts.fold(
        [
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
        ],
        |b, p| {
            [
                b[0].min(p[0]),
                b[1].max(p[0]),
                b[2].min(p[1]),
                b[3].max(p[1]),
            ]
        },
    )
}

/// The picture of `scene`, titled `title`, as an SVG document.
pub fn grasp_svg(scene: &GraspScene, title: &str) -> String {
    grasp_document(scene, title, 0.0).0.to_string()
}

/// Where the side view's plates lie: their X range in the document.
#[derive(Debug, Clone, Copy)]
pub(crate) struct SideView {
    pub x0: f64,
    pub x1: f64,
}

/// A plate of the side view at height `z` (mm).
pub(crate) fn plate(class: &str, side: SideView, z: f64) -> Rectangle {
    Rectangle::new()
        .set("class", class)
        .set("data-z", z)
        .set("x", side.x0 - PANEL_MARGIN * 0.5)
        .set("y", -(z + if z > 0.0 { 1.5 } else { 0.0 }))
        .set("width", side.x1 - side.x0 + PANEL_MARGIN)
        .set("height", 1.5)
        .set("fill", "#777")
}

/// `points` attribute of a polygon in the top view (y up).
pub(crate) fn polygon_points(pts: &[[f64; 2]]) -> String {
    points(pts)
}

/// The document of [`grasp_svg`] (with room above the side view for a jaw opened to
/// `open_to` mm) and where its side view is.
pub(crate) fn grasp_document(
    scene: &GraspScene,
    title: &str,
    open_to: f64,
) -> (Document, SideView) {
    let k = f64::from(scene.grid.max(1) - 1) * scene.pitch;
    let top = bounds(scene.outline.iter().copied().chain([[0.0, 0.0], [k, k]]));
    let side = bounds(
        scene
            .silhouette
            .iter()
            .copied()
            .chain([[top[0], 0.0], [top[1], scene.jaw.max(open_to)]]),
    );
    let m = PANEL_MARGIN;
    let top_w = top[1] - top[0] + 2.0 * m;
    let shift = top[1] + 2.0 * m - side[0]; // the side panel starts right of the top panel
    let width = top_w + side[1] - side[0] + 2.0 * m;
    let (y0, y1) = (top[2].min(side[2]) - m, top[3].max(side[3]) + m + 8.0);
    let mut doc = Document::new()
        .set("viewBox", (top[0] - m, -y1, width, y1 - y0))
        .set("width", width)
        .set("height", y1 - y0)
        .add(svg::node::element::Title::new(title));

    // Top view.
    let mut view = Group::new().set("id", "top-view");
    view = view.add(label(
        top[0],
        top[3] + m * 0.4 + 4.0,
        4.0,
        format!("{title}: top view"),
    ));
    for q in 0..scene.grid {
        for r in 0..scene.grid {
            view = view.add(
                Circle::new()
                    .set("class", "grid")
                    .set("cx", f64::from(q) * scene.pitch)
                    .set("cy", -f64::from(r) * scene.pitch)
                    .set("r", 0.4)
                    .set("fill", "#bbb"),
            );
        }
    }
    view = view
        .add(
            Polygon::new()
                .set("class", "part")
                .set("points", points(&scene.outline))
                .set("fill", "#cfe3ff")
                .set("stroke", "#2b5fad")
                .set("stroke-width", 0.3),
        )
        .add(
            Polygon::new()
                .set("class", "support")
                .set("points", points(&scene.support))
                .set("fill", "#9ed39e")
                .set("fill-opacity", 0.6)
                .set("stroke", "#2e7d32")
                .set("stroke-width", 0.3),
        )
        .add(
            Polygon::new()
                .set("class", "part-edge")
                .set("points", points(&scene.outline))
                .set("fill", "none")
                .set("stroke", "#2b5fad")
                .set("stroke-width", 0.4),
        )
        .add(
            Circle::new()
                .set("class", "cop")
                .set("cx", scene.cop[0])
                .set("cy", -scene.cop[1])
                .set("r", 0.8)
                .set("fill", "#2e7d32"),
        );
    for (i, p) in scene.pins.iter().enumerate() {
        view = view
            .add(
                Circle::new()
                    .set("class", "pin")
                    .set("data-pin", i + 1)
                    .set("data-q", p.q)
                    .set("data-r", p.r)
                    .set("data-h", p.h)
                    .set("cx", p.at[0])
                    .set("cy", -p.at[1])
                    .set("r", scene.pin_radius)
                    .set("fill", "#c62828"),
            )
            .add(label(
                p.at[0] + 1.5,
                p.at[1] + 1.5,
                3.0,
                format!("h {}", p.h),
            ))
            .add(
                Circle::new()
                    .set("class", "contact")
                    .set("data-pin", i + 1)
                    .set("cx", p.contact[0])
                    .set("cy", -p.contact[1])
                    .set("r", 0.35)
                    .set("fill", "#000"),
            );
    }
    doc = doc.add(view);

    // Side view: the bottom plate at 0, the top plate at the jaw separation.
    let (sx0, sx1) = (side[0] + shift, side[1] + shift);
    let mut view = Group::new().set("id", "side-view");
    view = view.add(label(sx0, side[3] + m * 0.4 + 4.0, 4.0, "side view"));
    let side_view = SideView { x0: sx0, x1: sx1 };
    for (class, z) in [("plate bottom", 0.0), ("plate top", scene.jaw)] {
        view = view.add(plate(class, side_view, z));
    }
    let shifted: Vec<[f64; 2]> = scene
        .silhouette
        .iter()
        .map(|p| [p[0] + shift, p[1]])
        .collect();
    view = view.add(
        Polygon::new()
            .set("class", "part")
            .set("points", points(&shifted))
            .set("fill", "#cfe3ff")
            .set("stroke", "#2b5fad")
            .set("stroke-width", 0.3),
    );
    for (i, p) in scene.pins.iter().enumerate() {
        let x = p.at[0] + shift;
        if scene.jaw - p.tip > 1e-9 {
            view = view.add(
                Line::new()
                    .set("class", "shaft")
                    .set("data-pin", i + 1)
                    .set("data-tip", p.tip)
                    .set("x1", x)
                    .set("y1", -p.tip)
                    .set("x2", x)
                    .set("y2", -scene.jaw)
                    .set("stroke", "#c62828")
                    .set("stroke-width", 2.0 * scene.pin_radius),
            );
        }
        view = view.add(
            Circle::new()
                .set("class", "tip")
                .set("cx", x)
                .set("cy", -p.tip)
                .set("r", scene.pin_radius)
                .set("fill", "#c62828"),
        );
    }
    doc = doc.add(view);
    (doc, side_view)
}
