//! `weft_garment_options`: the options of `weft_garment_solve_with`, their defaults (the
//! Rust `GarmentOptions::default()`, never retyped) and their checks, each refusal naming
//! the C field.

use super::boundary::{ffi_value, Failure};
use super::solver::{weft_method, RawMethod};
use crate::garment::GarmentOptions;
use crate::Method;

/// Options of `weft_garment_solve_with`. Always start from `weft_garment_options_default()`
/// and change fields, so that fields added in later versions get their defaults.
#[repr(C)]
#[allow(non_camel_case_types)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct weft_garment_options {
    /// The energy of every piece (default `WEFT_METHOD_CHEBYSHEV`; `WEFT_METHOD_ARAP`
    /// too, not `WEFT_METHOD_LSCM`: the joint solve iterates).
    pub method: RawMethod,
    /// Smallest allowed yarn angle in degrees, 0 to 90 (default 0 = no limit), in the
    /// separate and the joint flattening: every face's shear stays at most
    /// 90 - shear_limit_deg degrees. The joint optimum eases a seam sewn to a fuller piece
    /// by shearing the weave; this bounds that shear.
    pub shear_limit_deg: f64,
    /// Most iterations of each piece's own flattening, the joint solve's start (default
    /// 1000; at least 1).
    pub piece_max_iterations: u32,
    /// Anderson acceleration history of the separate and the joint iterations, 0 to 50
    /// (default 5; 0 = plain local-global iterations).
    pub anderson_history: u32,
    /// Seam weight relative to the cotangent weights (default 1000; positive and finite):
    /// the seams' two sides differ in uv length by O(1/seam_weight).
    pub seam_weight: f64,
    /// Most joint local-global iterations (default 500).
    pub max_iterations: u32,
    /// The joint iterations stop once every seam's relative length difference is at most
    /// this (default 1e-4; finite, >= 0) and the joint objective has settled.
    pub seam_tolerance: f64,
    /// Balance the pieces' relative errors (default true): a piece nearly exact on its
    /// own resists the seams' compromise up to `max_balance` times more than the worst.
    pub balance: bool,
    /// The largest face weight the balance gives a piece (default 4; finite, >= 1).
    pub max_balance: f64,
    /// L-BFGS history of the joint iterations, 0 to 50 (default 0: Anderson).
    pub lbfgs_history: u32,
    /// Solve each seam's common length exactly in every global step (default false).
    pub seam_split: bool,
    /// Most joint Newton (Levenberg-Marquardt) steps after the local-global phase (default
    /// 100, at most 10000; 0 = no polish; Chebyshev only). They run only while some piece's
    /// error exceeds `piece_error_ratio` times its reference (see `weft_piece_report`).
    pub newton_iterations: u32,
    /// The quality the Newton polish works towards (default 2; finite, >= 0): it stops once
    /// every piece's `error_ratio` is at most this.
    pub piece_error_ratio: f64,
    /// The Newton polish's work budget (default 2000000): the steps' face counts, failed
    /// attempts included, sum to at most this, so a garment of large pieces stops in
    /// bounded time with a result independent of the machine (`newton_stop` of
    /// `weft_garment_report` says `WEFT_NEWTON_STOP_BUDGET` then).
    pub newton_work: u64,
}

/// The default garment options (those of the Rust `GarmentOptions::default()`): Chebyshev,
/// no shear limit, 1000 separate iterations, Anderson history 5, seam weight 1000, 500
/// joint iterations, seam tolerance 1e-4, balance on with at most 4, no L-BFGS, no seam
/// split, up to 100 Newton steps towards a piece error ratio of 2 within a work of 2000000
/// face steps.
#[no_mangle]
pub extern "C" fn weft_garment_options_default() -> weft_garment_options {
    let fallback = options_from(&GarmentOptions::default());
    ffi_value(fallback, || options_from(&GarmentOptions::default()))
}

/// The C struct of `o`. Every field of [`GarmentOptions`] is named here, none with `..`: a
/// field added to it does not compile until it is carried over or left out on purpose.
pub(super) fn options_from(o: &GarmentOptions) -> weft_garment_options {
    let GarmentOptions {
        solver,
        seam_weight,
        max_iterations,
        seam_tolerance,
        balance,
        max_balance,
        lbfgs_history,
        seam_split,
        newton_iterations,
        piece_error_ratio,
        newton_work,
    } = o;
    weft_garment_options {
        method: RawMethod(match solver.method {
            Method::Chebyshev => weft_method::Chebyshev,
            Method::Arap => weft_method::Arap,
            Method::Lscm => weft_method::Lscm,
        } as u32),
        shear_limit_deg: solver.shear_limit_deg,
        piece_max_iterations: solver.max_iterations,
        anderson_history: solver.anderson_history,
        seam_weight: *seam_weight,
        max_iterations: *max_iterations,
        seam_tolerance: *seam_tolerance,
        balance: *balance,
        max_balance: *max_balance,
        lbfgs_history: *lbfgs_history,
        seam_split: *seam_split,
        newton_iterations: *newton_iterations,
        piece_error_ratio: *piece_error_ratio,
        newton_work: *newton_work,
    }
}

/// Copies one C field into the Rust options.
type Setter = fn(&weft_garment_options, &mut GarmentOptions) -> Result<(), Failure>;

/// Every field of the C struct with the assignment that carries it into [`GarmentOptions`]:
/// the conversion applies them all, the checks one at a time (see [`options_to`]).
const FIELDS: &[(&str, Setter)] = &[
    ("method", |o, g| {
        g.solver.method = method_from(o.method)?;
        Ok(())
    }),
    ("shear_limit_deg", |o, g| {
        g.solver.shear_limit_deg = o.shear_limit_deg;
        Ok(())
    }),
    ("piece_max_iterations", |o, g| {
        g.solver.max_iterations = o.piece_max_iterations;
        Ok(())
    }),
    ("anderson_history", |o, g| {
        g.solver.anderson_history = o.anderson_history;
        Ok(())
    }),
    ("seam_weight", |o, g| {
        g.seam_weight = o.seam_weight;
        Ok(())
    }),
    ("max_iterations", |o, g| {
        g.max_iterations = o.max_iterations;
        Ok(())
    }),
    ("seam_tolerance", |o, g| {
        g.seam_tolerance = o.seam_tolerance;
        Ok(())
    }),
    ("balance", |o, g| {
        g.balance = o.balance;
        Ok(())
    }),
    ("max_balance", |o, g| {
        g.max_balance = o.max_balance;
        Ok(())
    }),
    ("lbfgs_history", |o, g| {
        g.lbfgs_history = o.lbfgs_history;
        Ok(())
    }),
    ("seam_split", |o, g| {
        g.seam_split = o.seam_split;
        Ok(())
    }),
    ("newton_iterations", |o, g| {
        g.newton_iterations = o.newton_iterations;
        Ok(())
    }),
    ("piece_error_ratio", |o, g| {
        g.piece_error_ratio = o.piece_error_ratio;
        Ok(())
    }),
    ("newton_work", |o, g| {
        g.newton_work = o.newton_work;
        Ok(())
    }),
];

fn method_from(m: RawMethod) -> Result<Method, Failure> {
    match m.0 {
        m if m == weft_method::Chebyshev as u32 => Ok(Method::Chebyshev),
        m if m == weft_method::Arap as u32 => Ok(Method::Arap),
        m if m == weft_method::Lscm as u32 => Ok(Method::Lscm),
        m => Err(Failure::invalid(format!("{m} is not a weft_method"))),
    }
}

/// The Rust options of `o`, checked: a value out of range is `WEFT_ERR_INVALID_ARGUMENT`
/// with the message `options.FIELD: ...`. Each field is first checked alone on top of the
/// defaults by [`GarmentOptions::check`] (the ranges live there, once), which names the
/// field at fault; then all together, for what only a combination refuses.
pub(super) fn options_to(o: &weft_garment_options) -> Result<GarmentOptions, Failure> {
    let mut all = GarmentOptions::default();
    for (name, set) in FIELDS {
        let named = |mut f: Failure| {
            f.message = format!("options.{name}: {}", f.message);
            f
        };
        let mut alone = GarmentOptions::default();
        set(o, &mut alone).map_err(named)?;
        alone.check().map_err(|e| named(e.into()))?;
        set(o, &mut all)?;
    }
    all.check().map_err(|e| {
        let mut f = Failure::from(e);
        f.message = format!("options: {}", f.message);
        f
    })?;
    Ok(all)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_round_trip_and_every_field_is_carried() {
        let d = weft_garment_options_default();
        assert_eq!(options_to(&d).unwrap(), GarmentOptions::default());
        assert_eq!(d.newton_iterations, crate::garment::NEWTON_ITERATIONS);
        assert_eq!(d.piece_error_ratio, crate::garment::PIECE_ERROR_RATIO);
        assert_eq!(FIELDS.len(), 14);
        // Each setter changes the Rust options: none is a no-op, so none was forgotten.
        let changed = weft_garment_options {
            method: RawMethod(weft_method::Arap as u32),
            shear_limit_deg: 30.0,
            piece_max_iterations: 7,
            anderson_history: 2,
            seam_weight: 5.0,
            max_iterations: 9,
            seam_tolerance: 0.5,
            balance: false,
            max_balance: 2.0,
            lbfgs_history: 3,
            seam_split: true,
            newton_iterations: 4,
            piece_error_ratio: 1.5,
            newton_work: 11,
        };
        for (name, set) in FIELDS {
            let mut g = GarmentOptions::default();
            set(&changed, &mut g).unwrap();
            assert_ne!(g, GarmentOptions::default(), "{name}");
        }
        assert_eq!(options_from(&options_to(&changed).unwrap()), changed);
    }

    #[test]
    fn a_bad_field_is_named() {
        type Spoil = fn(&mut weft_garment_options);
        let cases: [(&str, Spoil); 9] = [
            ("options.seam_weight:", |o| o.seam_weight = -1.0),
            ("options.seam_weight:", |o| o.seam_weight = f64::NAN),
            ("options.max_balance:", |o| o.max_balance = 0.5),
            ("options.newton_iterations:", |o| {
                o.newton_iterations = 10_001
            }),
            ("options.piece_error_ratio:", |o| o.piece_error_ratio = -1.0),
            ("options.shear_limit_deg:", |o| o.shear_limit_deg = 91.0),
            ("options.method:", |o| {
                o.method = RawMethod(weft_method::Lscm as u32)
            }),
            ("options.method: 9 is not", |o| o.method = RawMethod(9)),
            ("options.piece_max_iterations:", |o| {
                o.piece_max_iterations = 0
            }),
        ];
        for (want, spoil) in cases {
            let mut o = weft_garment_options_default();
            spoil(&mut o);
            let e = options_to(&o).unwrap_err();
            assert_eq!(
                e.status,
                super::super::status::weft_status::WEFT_ERR_INVALID_ARGUMENT
            );
            assert!(e.message.starts_with(want), "{want}: {}", e.message);
        }
    }
}
