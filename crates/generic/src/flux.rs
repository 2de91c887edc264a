//! The `Flux` trait: a segregation flux F(phi) on [0, 1] with exact derivatives, and the
//! quantities of sections 3-4 that follow from F alone.

/// A segregation flux function F(phi) of the small-particle concentration phi in [0, 1],
/// with its exact first and second derivatives.
///
/// The segregation equation (4.3) is d(phi)/d(xi) + d(-S_r F(phi))/d(psi) = 0, so every
/// construction in this crate needs only `f`, `df` and `d2f`. Implementors must satisfy
/// (2.13), F(0) = F(1) = 0, and F > 0 inside (0, 1); [`crate::validate`] checks this.
pub trait Flux {
    /// F(phi).
    fn f(&self, phi: f64) -> f64;
    /// F'(phi).
    fn df(&self, phi: f64) -> f64;
    /// F''(phi).
    fn d2f(&self, phi: f64) -> f64;
    /// F'''(phi), where the implementor knows it exactly.
    fn d3f(&self, _phi: f64) -> Option<f64> {
        None
    }
    /// `[F, F', F'']` at once; implementors with shared work override it.
    fn eval2(&self, phi: f64) -> [f64; 3] {
        [self.f(phi), self.df(phi), self.d2f(phi)]
    }
    /// `[F, F']` at once.
    fn eval1(&self, phi: f64) -> [f64; 2] {
        [self.f(phi), self.df(phi)]
    }
    /// Rigorous enclosures of `[F, F', F'', F''']` over every phi in `x`, where the
    /// implementor can compute them (fluxes compiled from formulas); `None` otherwise.
    fn enclose(&self, _x: crate::interval::Interval) -> Option<[crate::interval::Interval; 4]> {
        None
    }
    /// What the interval search proved at construction, if it ran.
    fn certificate(&self) -> Option<&crate::rigorous::Certificate> {
        None
    }
    /// A short name for messages.
    fn name(&self) -> String {
        "flux".to_string()
    }
    /// The factor already applied to the underlying formula to normalise it (1 if none);
    /// the analysis reports `scale` as this factor times 1/(4 max F).
    fn applied_scale(&self) -> f64 {
        1.0
    }
}

/// Forward every method to the pointee (references and boxes of fluxes are fluxes).
macro_rules! forward_flux {
    ($($ty:ty),*) => {$(
        impl<T: Flux + ?Sized> Flux for $ty {
            fn f(&self, phi: f64) -> f64 {
                (**self).f(phi)
            }
            fn df(&self, phi: f64) -> f64 {
                (**self).df(phi)
            }
            fn d2f(&self, phi: f64) -> f64 {
                (**self).d2f(phi)
            }
            fn d3f(&self, phi: f64) -> Option<f64> {
                (**self).d3f(phi)
            }
            fn eval2(&self, phi: f64) -> [f64; 3] {
                (**self).eval2(phi)
            }
            fn eval1(&self, phi: f64) -> [f64; 2] {
                (**self).eval1(phi)
            }
            fn enclose(
                &self,
                x: crate::interval::Interval,
            ) -> Option<[crate::interval::Interval; 4]> {
                (**self).enclose(x)
            }
            fn certificate(&self) -> Option<&crate::rigorous::Certificate> {
                (**self).certificate()
            }
            fn name(&self) -> String {
                (**self).name()
            }
            fn applied_scale(&self) -> f64 {
                (**self).applied_scale()
            }
        }
    )*};
}

forward_flux!(&T, Box<T>);

/// A flux given by Rust closures (for tests and quick experiments).
pub struct FnFlux<F, D, D2> {
    /// F.
    pub f: F,
    /// F'.
    pub df: D,
    /// F''.
    pub d2f: D2,
    /// Name for messages.
    pub name: String,
}

impl<F, D, D2> Flux for FnFlux<F, D, D2>
where
    F: Fn(f64) -> f64,
    D: Fn(f64) -> f64,
    D2: Fn(f64) -> f64,
{
    fn f(&self, phi: f64) -> f64 {
        (self.f)(phi)
    }
    fn df(&self, phi: f64) -> f64 {
        (self.df)(phi)
    }
    fn d2f(&self, phi: f64) -> f64 {
        (self.d2f)(phi)
    }
    fn name(&self) -> String {
        self.name.clone()
    }
}

/// The quadratic flux of Gray & Thornton (2005), F = phi (1 - phi), eq. (2.14).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Quadratic;

impl Flux for Quadratic {
    fn f(&self, phi: f64) -> f64 {
        phi * (1.0 - phi)
    }
    fn df(&self, phi: f64) -> f64 {
        1.0 - 2.0 * phi
    }
    fn d2f(&self, _phi: f64) -> f64 {
        -2.0
    }
    fn d3f(&self, _phi: f64) -> Option<f64> {
        Some(0.0)
    }
    fn name(&self) -> String {
        "quadratic".to_string()
    }
}

/// Gradient c(phi) = -S_r F'(phi) of the characteristics in (xi, psi), eq. (4.7).
pub fn characteristic_speed<F: Flux + ?Sized>(flux: &F, sr: f64, phi: f64) -> f64 {
    -sr * flux.df(phi)
}

/// Gradient c(phi_+, phi_-) = -S_r `[[F]] / [[phi]]` of a shock, eq. (4.9). For equal states
/// it is the characteristic speed, the limit of the chord.
pub fn shock_speed<F: Flux + ?Sized>(flux: &F, sr: f64, phi_plus: f64, phi_minus: f64) -> f64 {
    let d = phi_plus - phi_minus;
    if d == 0.0 {
        characteristic_speed(flux, sr, phi_plus)
    } else {
        -sr * (flux.f(phi_plus) - flux.f(phi_minus)) / d
    }
}

/// Normal segregation velocities relative to the bulk, eq. (3.1):
/// `(w_l - w, w_s - w) = (S_r F/(1 - phi), -S_r F/phi)`.
///
/// At the pure phases the quotients are replaced by their limits, -F'(1) at phi = 1 for the
/// large particles and F'(0) at phi = 0 for the small ones, so the values stay finite.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SegregationVelocities {
    /// Large-particle velocity relative to the bulk, w_l - w (upward positive).
    pub large: f64,
    /// Small-particle velocity relative to the bulk, w_s - w (negative: downward).
    pub small: f64,
}

/// Segregation velocities (3.1) at `phi` for segregation number `sr`.
pub fn segregation_velocities<F: Flux + ?Sized>(
    flux: &F,
    sr: f64,
    phi: f64,
) -> SegregationVelocities {
    let large = if phi >= 1.0 {
        -flux.df(1.0)
    } else {
        flux.f(phi) / (1.0 - phi)
    };
    let small = if phi <= 0.0 {
        flux.df(0.0)
    } else {
        flux.f(phi) / phi
    };
    SegregationVelocities {
        large: sr * large,
        small: -sr * small,
    }
}
