//! What the render tests share: a bundled part with its grasps or graph on a small
//! plate, and the SVG read back as elements and numbers.

use pingrip_geometry::Part;
use pingrip_geometry::polygon::ConvexPolygon;
use pingrip_planner::ManipulationGraph;
use pingrip_planner::enumerate;
use pingrip_planner::{EnumerateOptions, GraspSet, Gripper, PreparedPart, build_graph};
use std::collections::HashMap;
use svg::node::element::tag::Type;
use svg::parser::Event;

/// A bundled part prepared for the default gripper on a `grid`×`grid` plate, with every
/// grasp.
pub fn grasps(name: &str, grid: u32) -> (Part, Gripper, PreparedPart, GraspSet) {
    let part = pingrip_test_fixtures::bundled(name);
    let g = pingrip_test_fixtures::gripper(grid);
    let prep = PreparedPart::new(&part, &g);
    let set = enumerate(&prep, &g, &EnumerateOptions::default());
    (part, g, prep, set)
}

/// [`grasps`] and the manipulation graph of the feasible ones.
pub fn graph(name: &str, grid: u32) -> (Part, Gripper, PreparedPart, ManipulationGraph) {
    let (part, g, prep, set) = grasps(name, grid);
    let graph = build_graph(&prep, set, &g, Default::default()).expect("graph");
    (part, g, prep, graph)
}

/// Every element of `svg` as (tag, attributes), start and empty tags only.
pub fn elements(svg: &str) -> Vec<(String, HashMap<String, String>)> {
    svg::read(svg)
        .expect("the SVG parses")
        .filter_map(|e| match e {
            Event::Tag(tag, Type::Start | Type::Empty, attrs) => Some((
                tag.to_string(),
                attrs
                    .iter()
                    .map(|(k, v)| (k.clone(), v.to_string()))
                    .collect(),
            )),
            _ => None,
        })
        .collect()
}

/// The attributes of the elements of class `class`.
pub fn of_class<'a>(
    els: &'a [(String, HashMap<String, String>)],
    class: &str,
) -> Vec<&'a HashMap<String, String>> {
    els.iter()
        .filter(|(_, a)| a.get("class").is_some_and(|v| v == class))
        .map(|(_, a)| a)
        .collect()
}

/// Attribute `k` as a number.
pub fn num(a: &HashMap<String, String>, k: &str) -> f64 {
    a[k].parse()
        .unwrap_or_else(|_| panic!("{k} = {} is a number", a[k]))
}

/// A `points` attribute (SVG y down) as a polygon (y up).
pub fn polygon(a: &HashMap<String, String>) -> ConvexPolygon {
    let pts = a["points"]
        .split_whitespace()
        .map(|p| {
            let (x, y) = p.split_once(',').expect("x,y");
            [x.parse::<f64>().unwrap(), -y.parse::<f64>().unwrap()]
        })
        .collect();
    ConvexPolygon::new(pts)
}
