//! Drawings of flattenings for cutting and CAD software (the OBJ files are `crate::io`'s).
//!
//! - [`svg`]: the pattern piece (cut line, sew line, grain line, isolines, labels) as SVG at
//!   true scale, and pictures of per-face fields (shear angle, Chebyshev error) with a legend.
//! - [`dxf`]: the pattern piece as DXF R12 (AC1009), with named layers or with the
//!   AAMA/ASTM D6673 layer numbers (1 boundary, 7 grain line, 8 internal lines, 14 sew line).
//!
//! - [`sheet`]: several pieces side by side on one sheet (a garment), SVG and DXF.
//! - every file is written through [`crate::io::write_file`]: a temporary
//!   file renamed over the path, so a failed write keeps the old file.
//!
//! Scale: drawing coordinates are `scale · uv` in the drawing [`Units`] (default 1 mm per
//! uv unit: a mesh modelled in millimetres draws at true size with the defaults).

pub mod dxf;
pub mod sheet;
pub mod svg;

pub use self::dxf::{to_dxf_string, write_dxf, DxfOptions};
pub use svg::{field_svg, pattern_svg, write_field_svg, write_pattern_svg, FaceField, SvgOptions};

use crate::error::{Error, Result};
use std::path::Path;

/// The length unit of a drawing.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Units {
    /// Millimetres (the default).
    #[default]
    Mm,
    /// Centimetres.
    Cm,
    /// Inches.
    In,
}

impl Units {
    /// The SVG length suffix: "mm", "cm" or "in".
    pub fn suffix(self) -> &'static str {
        match self {
            Units::Mm => "mm",
            Units::Cm => "cm",
            Units::In => "in",
        }
    }

    /// The DXF `$INSUNITS` code: 4 mm, 5 cm, 1 inch.
    pub fn insunits(self) -> i32 {
        match self {
            Units::Mm => 4,
            Units::Cm => 5,
            Units::In => 1,
        }
    }

    /// Millimetres per unit.
    pub fn millimetres(self) -> f64 {
        match self {
            Units::Mm => 1.0,
            Units::Cm => 10.0,
            Units::In => 25.4,
        }
    }

    /// Parses "mm", "cm" or "in".
    pub fn parse(text: &str) -> Result<Units> {
        match text {
            "mm" => Ok(Units::Mm),
            "cm" => Ok(Units::Cm),
            "in" => Ok(Units::In),
            other => Err(Error::invalid_argument(format!(
                "unknown unit {other:?}: use mm, cm or in"
            ))),
        }
    }
}

/// Writes `text` to `path` ([`crate::io::write_file`]); a failure is `Io` naming the path.
pub(crate) fn write_text(path: &Path, text: &str) -> Result<()> {
    crate::io::write_file(path, |w| w.write_all(text.as_bytes()))
}

/// A finite positive scale, or `InvalidArgument`.
pub(crate) fn check_scale(scale: f64) -> Result<()> {
    if scale.is_finite() && scale > 0.0 {
        Ok(())
    } else {
        Err(Error::invalid_argument(format!(
            "the drawing scale must be positive and finite, got {scale}"
        )))
    }
}
