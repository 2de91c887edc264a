//! Section 6.3: the Bagnold (6.30) and exponential (6.35) velocity profiles, their psi(z)
//! maps (4.2) and inverses, and the user-profile path (quadrature and Newton) against the
//! closed-form Bagnold map.

use segflux_generic::VelocityProfile;

use crate::check::{Checks, Quantity};

pub(crate) fn compare_velocity_profiles(ck: &mut Checks) {
    let chk = ck.get(Quantity::VelocityProfiles);
    let bag = VelocityProfile::Bagnold;
    for i in 0..=50 {
        let z = i as f64 / 50.0;
        chk.num(
            &format!("bagnold u z={z}"),
            bag.u(z),
            segflux_cubic::bagnold_u(z),
        );
        chk.num(
            &format!("bagnold psi z={z}"),
            bag.psi(z),
            segflux_cubic::bagnold_psi(z),
        );
        let psi = z;
        match bag.z(psi) {
            Ok(v) => chk.num(
                &format!("bagnold z psi={psi}"),
                v,
                segflux_cubic::bagnold_z(psi),
            ),
            Err(e) => chk.fail(&format!("bagnold z psi={psi}"), e.to_string()),
        }
        for beta in [-2.0, 0.5, 3.3] {
            let ex = VelocityProfile::Exponential { beta };
            chk.num(
                &format!("exp({beta}) psi z={z}"),
                ex.psi(z),
                segflux_cubic::exponential_psi(z, beta),
            );
            match ex.z(psi) {
                Ok(v) => chk.num(
                    &format!("exp({beta}) z psi={psi}"),
                    v,
                    segflux_cubic::exponential_z(psi, beta),
                ),
                Err(e) => chk.fail(&format!("exp({beta}) z psi={psi}"), e.to_string()),
            }
        }
    }
    // The user-profile path (quadrature + Newton) against the closed-form Bagnold map.
    let user =
        VelocityProfile::parse_user("bagnold-formula", "1 - (1 - z)^1.5").expect("valid formula");
    for i in 0..=20 {
        let z = i as f64 / 20.0;
        chk.num(
            &format!("user bagnold psi z={z}"),
            user.psi(z),
            segflux_cubic::bagnold_psi(z),
        );
    }
}
