use segflux_fv::{simulate, Config, Grid, Inflow, Order};
fn main() {
    let flux = segflux_generic::load_flux("cubic", &["gamma=0.9".to_string()]).unwrap();
    for order in [Order::First, Order::Second] {
        for n in [400, 800, 1600] {
            let t = std::time::Instant::now();
            let run = simulate(
                &flux,
                Grid::uniform(n).unwrap(),
                &Inflow::Homogeneous { phi0: 0.5 },
                Config::new(0.5).order(order),
                7.48,
                &[],
                &mut |_| {},
            )
            .unwrap();
            let dt = t.elapsed().as_secs_f64();
            println!(
                "{order:?} N {n} steps {} {:.3}s {:.1} ns/cell-step",
                run.stats.steps,
                dt,
                dt * 1e9 / (run.stats.steps * n) as f64
            );
        }
    }
}
