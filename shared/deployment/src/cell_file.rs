//! The cell file (`deploy/cell.toml`): the gripper, the planner's load options and the
//! actuators' timing, as parsed ([`CellFile`], [`parse`]); where it is found and read is
//! [`crate::locate`].

use pingrip_planner::Gripper;
use serde::{Deserialize, Deserializer, Serialize};

use crate::error::InvalidValue;

/// The default coplanarity tolerance (relative to the bounding-box diagonal).
pub const DEFAULT_COPLANAR_TOLERANCE: f64 = 1e-6;

/// The default settle time after each motion (s), when the cell file gives none.
pub const DEFAULT_SETTLE_S: f64 = 0.05;

/// The whole cell file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, rename_all = "kebab-case")]
pub struct CellFile {
    /// The gripper (every key required: a cell must say what hardware it is).
    pub gripper: Gripper,
    /// Planner options; the section and each key are optional.
    #[serde(default)]
    pub planner: PlannerSection,
    /// The actuators' timing beyond the gripper's speeds; the section and each key are
    /// optional.
    #[serde(default)]
    pub actuation: ActuationSection,
}

impl CellFile {
    /// The cell of `gripper` with the default planner options and actuation.
    pub fn of(gripper: Gripper) -> Self {
        CellFile {
            gripper,
            planner: PlannerSection::default(),
            actuation: ActuationSection::default(),
        }
    }
}

/// The `[planner]` section.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, rename_all = "kebab-case")]
pub struct PlannerSection {
    /// Coplanarity tolerance of mesh loading, relative to the bounding-box diagonal.
    #[serde(default = "default_coplanar_tolerance")]
    pub coplanar_tolerance: f64,
}

fn default_coplanar_tolerance() -> f64 {
    DEFAULT_COPLANAR_TOLERANCE
}

impl Default for PlannerSection {
    fn default() -> Self {
        PlannerSection {
            coplanar_tolerance: DEFAULT_COPLANAR_TOLERANCE,
        }
    }
}

/// The `[actuation]` section: how the actuators behave beyond the gripper's speeds, for
/// the simulated gripper's timing and the emulated controller.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, rename_all = "kebab-case")]
pub struct ActuationSection {
    /// Time (s) a motion takes to settle after the actuator stopped, before its end is
    /// reported; a finite number, 0 or more. Default [`DEFAULT_SETTLE_S`].
    #[serde(
        default = "default_settle_s",
        deserialize_with = "non_negative_seconds"
    )]
    pub settle_s: f64,
    /// Coulomb friction coefficient of the bottom plate, 0 or more: what the simulated
    /// gripper and `plan --robust` assume. Default 0 (the paper's frictionless plate).
    #[serde(default, deserialize_with = "non_negative")]
    pub plate_friction: f64,
    /// How far the jaw may stop from its target (mm), 0 or more; also its in-position
    /// window. Default 0.
    #[serde(default, deserialize_with = "non_negative")]
    pub jaw_error_mm: f64,
    /// How far a pin may stop from its extension (mm), 0 or more. Default 0.
    #[serde(default, deserialize_with = "non_negative")]
    pub pin_error_mm: f64,
}

fn default_settle_s() -> f64 {
    DEFAULT_SETTLE_S
}

impl Default for ActuationSection {
    fn default() -> Self {
        ActuationSection {
            settle_s: DEFAULT_SETTLE_S,
            plate_friction: 0.0,
            jaw_error_mm: 0.0,
            pin_error_mm: 0.0,
        }
    }
}

/// A duration in seconds that is finite and not negative; refused at parse time, so
/// the message names the line and the key.
fn non_negative_seconds<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    finite_non_negative(d, " s", "a finite number of seconds")
}

/// A quantity that is finite and not negative, refused at parse time like
/// [`non_negative_seconds`].
fn non_negative<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    finite_non_negative(d, "", "a finite number")
}

/// The number, or an error that shows it with `unit` and says it must be `what`, 0 or
/// more.
fn finite_non_negative<'de, D: Deserializer<'de>>(
    d: D,
    unit: &str,
    what: &str,
) -> Result<f64, D::Error> {
    let s = f64::deserialize(d)?;
    if s.is_finite() && s >= 0.0 {
        Ok(s)
    } else {
        Err(serde::de::Error::custom(format!(
            "{s}{unit}: must be {what}, 0 or more"
        )))
    }
}

/// Parses cell TOML; an error is the 1-based line (when known) and the message, which
/// names the key (`gripper.grid: ...`) when the position points at one.
pub fn parse(text: &str) -> Result<CellFile, (Option<usize>, String)> {
    toml::from_str(text).map_err(|e| {
        let message = e.message().trim_end().to_owned();
        match e.span() {
            Some(span) => {
                let line = text[..span.start.min(text.len())].matches('\n').count() + 1;
                let message = match key_at(text, line) {
                    Some(key) => format!("{key}: {message}"),
                    None => message,
                };
                (Some(line), message)
            }
            None => (None, message),
        }
    })
}

/// The dotted key (`section.key`) assigned on 1-based `line`, if the line is `key = ..`;
/// the section alone if the line is a `[section]` header.
fn key_at(text: &str, line: usize) -> Option<String> {
    let lines: Vec<&str> = text.lines().collect();
    let here = lines.get(line.checked_sub(1)?)?.trim();
    let section = lines[..line - 1]
        .iter()
        .rev()
        .map(|l| l.trim())
        .find_map(header)
        .unwrap_or_default();
    if let Some(h) = header(here) {
        return Some(format!("[{h}]"));
    }
    let (key, _) = here.split_once('=')?;
    let key = key.trim().trim_matches('"');
    if key.is_empty() || key.starts_with('#') {
        return None;
    }
    Some(if section.is_empty() {
        key.to_owned()
    } else {
        format!("{section}.{key}")
    })
}

/// The name of a `[section]` header line.
fn header(line: &str) -> Option<&str> {
    let inner = line.strip_prefix('[')?.split(']').next()?;
    (!inner.starts_with('[')).then(|| inner.trim())
}

impl CellFile {
    /// Checks the values (the gripper's and the planner's); the error names the key.
    pub fn validate(&self) -> Result<(), InvalidValue> {
        self.gripper
            .validate()
            .map_err(|e| InvalidValue::new(format!("gripper.{}", e.field), e.value, e.why))?;
        let t = self.planner.coplanar_tolerance;
        if !(t.is_finite() && t > 0.0) {
            return Err(InvalidValue::new(
                "planner.coplanar-tolerance",
                t,
                "must be a positive number",
            ));
        }
        Ok(())
    }

    /// The cell as TOML (for `pingrip cell`).
    pub fn to_toml(&self) -> Result<String, toml::ser::Error> {
        toml::to_string(self)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::EMBEDDED_CELL;

    #[test]
    fn embedded_cell_is_the_planner_default() {
        let cell = parse(EMBEDDED_CELL).expect("embedded cell parses");
        assert_eq!(cell.gripper, Gripper::default());
        assert_eq!(cell.planner, PlannerSection::default());
        assert_eq!(cell.actuation, ActuationSection::default());
        assert_eq!(cell.validate(), Ok(()));
    }

    #[test]
    fn unknown_key_names_line_and_key() {
        let text = "[gripper]\ngrid = 8\npitchh = 10.0\n";
        let (line, msg) = parse(text).unwrap_err();
        assert_eq!(line, Some(3));
        assert!(msg.starts_with("gripper.pitchh: "), "{msg}");
        assert!(msg.contains("unknown field"), "{msg}");
    }

    #[test]
    fn wrong_type_names_the_key() {
        let text = EMBEDDED_CELL.replace("grid = 8", "grid = \"eight\"");
        let (line, msg) = parse(&text).unwrap_err();
        let expected = text.lines().position(|l| l.starts_with("grid")).unwrap() + 1;
        assert_eq!(line, Some(expected));
        assert!(msg.starts_with("gripper.grid: "), "{msg}");
    }

    #[test]
    fn missing_key_is_named() {
        let text = EMBEDDED_CELL.replace("jaw-max = 120.0", "");
        let (_, msg) = parse(&text).unwrap_err();
        assert!(msg.contains("jaw-max"), "{msg}");
    }

    #[test]
    fn planner_section_is_optional() {
        let text = EMBEDDED_CELL.split("[planner]").next().unwrap().to_owned();
        assert_eq!(parse(&text).unwrap().planner, PlannerSection::default());
    }

    #[test]
    fn actuation_section_is_optional_and_gives_the_settle_time() {
        let base = EMBEDDED_CELL
            .split("[actuation]")
            .next()
            .unwrap()
            .to_owned();
        assert_eq!(parse(&base).unwrap().actuation.settle_s, DEFAULT_SETTLE_S);
        let text = format!("{base}\n[actuation]\nsettle-s = 0.2\n");
        assert_eq!(parse(&text).unwrap().actuation.settle_s, 0.2);
        let text = format!("{base}\n[actuation]\nsettle-s = 0\n");
        assert_eq!(parse(&text).unwrap().actuation.settle_s, 0.0);
    }

    #[test]
    fn a_negative_or_unknown_actuation_key_names_line_and_key() {
        let base = EMBEDDED_CELL
            .split("[actuation]")
            .next()
            .unwrap()
            .to_owned();
        let lines = base.lines().count();
        let text = format!("{base}[actuation]\nsettle-s = -0.1\n");
        let (line, msg) = parse(&text).unwrap_err();
        assert_eq!(line, Some(lines + 2));
        assert!(msg.starts_with("actuation.settle-s: "), "{msg}");
        assert!(msg.contains("0 or more"), "{msg}");
        let text = format!("{base}[actuation]\nsettle = 0.1\n");
        let (_, msg) = parse(&text).unwrap_err();
        assert!(msg.starts_with("actuation.settle: "), "{msg}");
        assert!(msg.contains("unknown field"), "{msg}");
    }

    #[test]
    fn friction_and_actuator_errors_default_to_exact_and_refuse_negatives() {
        let base = EMBEDDED_CELL
            .split("[actuation]")
            .next()
            .unwrap()
            .to_owned();
        let a = parse(&base).unwrap().actuation;
        assert_eq!(
            (a.plate_friction, a.jaw_error_mm, a.pin_error_mm),
            (0.0, 0.0, 0.0)
        );
        let text = format!(
            "{base}[actuation]\nplate-friction = 0.15\njaw-error-mm = 0.02\npin-error-mm = 0.01\n"
        );
        let a = parse(&text).unwrap().actuation;
        assert_eq!(
            (a.plate_friction, a.jaw_error_mm, a.pin_error_mm),
            (0.15, 0.02, 0.01)
        );
        let lines = base.lines().count();
        for key in ["plate-friction", "jaw-error-mm", "pin-error-mm"] {
            let text = format!("{base}[actuation]\n{key} = -0.5\n");
            let (line, msg) = parse(&text).unwrap_err();
            assert_eq!(line, Some(lines + 2), "{key}");
            assert!(msg.starts_with(&format!("actuation.{key}: ")), "{msg}");
            assert!(msg.contains("0 or more"), "{msg}");
        }
    }

    #[test]
    fn toml_round_trips() {
        let cell = parse(EMBEDDED_CELL).unwrap();
        assert_eq!(parse(&cell.to_toml().unwrap()).unwrap(), cell);
    }
}
