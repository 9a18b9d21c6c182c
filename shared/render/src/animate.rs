//! An animated SVG from still frames: each frame shown in turn for a fixed time, looping,
//! by SMIL (`<animate>` of its opacity, discrete), so any browser plays it without script.

/// Width and height of an SVG document's root element, from its attributes.
fn size(svg: &str) -> (f64, f64) {
    let head = &svg[..svg.find('>').unwrap_or(svg.len())];
    let attr = |name: &str| {
        head.split(&format!(" {name}=\""))
            .nth(1)
            .and_then(|s| s.split('"').next())
            .and_then(|s| s.parse::<f64>().ok())
            .unwrap_or(0.0)
    };
    (attr("width"), attr("height"))
}

/// The frames (SVG documents) as one animated SVG, `seconds` per frame.
pub fn animated_svg(frames: &[String], seconds: f64) -> String {
    let n = frames.len().max(1);
    let (w, h) = frames
        .iter()
        .map(|f| size(f))
        .fold((0.0f64, 0.0f64), |a, b| (a.0.max(b.0), a.1.max(b.1)));
    let key_times: Vec<String> = (0..n)
        .map(|j| format!("{:.6}", j as f64 / n as f64))
        .collect();
    let mut out = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" viewBox=\"0 0 {w} {h}\">\n"
    );
    for (k, frame) in frames.iter().enumerate() {
        let values: Vec<&str> = (0..n).map(|j| if j == k { "1" } else { "0" }).collect();
        out.push_str(&format!(
            "<g class=\"frame\" data-frame=\"{}\" opacity=\"{}\">\n<animate attributeName=\"opacity\" \
             calcMode=\"discrete\" dur=\"{}s\" repeatCount=\"indefinite\" keyTimes=\"{}\" values=\"{}\"/>\n{}\n</g>\n",
            k + 1,
            if k == 0 { 1 } else { 0 },
            seconds * n as f64,
            key_times.join(";"),
            values.join(";"),
            frame
        ));
    }
    out.push_str("</svg>\n");
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every time slot shows exactly one frame, each frame shows in exactly its own slot,
    /// and every frame's drawing is inside.
    #[test]
    fn each_slot_shows_one_frame() {
        let frames: Vec<String> = (0..5)
            .map(|i| {
                format!(
                    "<svg width=\"{}\" height=\"20\"><title>frame {i}</title></svg>",
                    10 + i
                )
            })
            .collect();
        let svg = animated_svg(&frames, 1.5);
        assert!(
            svg.starts_with("<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"14\" height=\"20\"")
        );
        let values: Vec<Vec<u8>> = svg
            .split("values=\"")
            .skip(1)
            .map(|s| {
                s.split('"')
                    .next()
                    .unwrap()
                    .split(';')
                    .map(|v| v.parse().unwrap())
                    .collect()
            })
            .collect();
        assert_eq!(values.len(), 5);
        for slot in 0..5 {
            assert_eq!(
                values.iter().filter(|v| v[slot] == 1).count(),
                1,
                "slot {slot}"
            );
            assert_eq!(values[slot][slot], 1);
        }
        assert!(svg.contains("dur=\"7.5s\""));
        for i in 0..5 {
            assert!(svg.contains(&format!("<title>frame {i}</title>")));
        }
        svg::read(&svg)
            .expect("the animation parses")
            .for_each(drop);
    }
}
