//! Turns of a given radius on the traced families, by Newton's method from guesses, and
//! the zero-gravity limit.

use super::*;

impl SteadyTurns {
    /// The turns of `family` (and of its mirror image) whose rear wheel centre runs on a
    /// circle of `radius` (m, positive to the right): each sign change of the curvature
    /// error between neighbouring points, refined by [`SteadyTurns::solve`]. Ordered along
    /// the family.
    pub fn on_family(&self, family: &TurnFamily, radius: f64) -> Vec<SteadyTurn> {
        let mut out: Vec<SteadyTurn> = Vec::new();
        if !radius.is_finite() || radius == 0.0 {
            return out;
        }
        for mirror in [1.0, -1.0] {
            let target = 1.0 / (mirror * radius);
            for w in family.points.windows(2) {
                let k = |t: &SteadyTurn| 1.0 / t.radius_rear_wheel_centre - target;
                let (k0, k1) = (k(&w[0]), k(&w[1]));
                if !(k0.is_finite() && k1.is_finite()) || (k0 > 0.0) == (k1 > 0.0) {
                    continue;
                }
                let near = if k0.abs() < k1.abs() { &w[0] } else { &w[1] };
                let guess = [mirror * near.lean, wrap_angle(mirror * near.steer)];
                if let Ok(t) = self.solve(radius, guess) {
                    let fresh = out.iter().all(|o| {
                        (o.lean - t.lean).abs() + wrap_angle(o.steer - t.steer).abs() > 1e-8
                    });
                    if fresh && dist([t.lean, t.steer], guess) < 0.1 {
                        out.push(t);
                    }
                }
            }
        }
        out
    }

    /// Every hands-free turn of rear wheel centre radius `radius` (m, positive to the right)
    /// on the families, with the handlebar on `side` if given, ordered by increasing `|lean|`.
    pub fn at_radius(
        &self,
        radius: f64,
        side: Option<Handlebar>,
    ) -> Result<Vec<SteadyTurn>, BikeError> {
        if !radius.is_finite() || radius == 0.0 {
            return Err(InputError::InvalidOption {
                reason: format!("radius must be finite and nonzero, got {radius} m"),
            }
            .into());
        }
        let families = self.families(&FamilyOptions::default())?;
        let mut all: Vec<SteadyTurn> = families
            .iter()
            .flat_map(|f| self.on_family(f, radius))
            .filter(|t| side.is_none_or(|s| s == t.handlebar))
            .collect();
        all.sort_by(|a, b| a.lean.abs().total_cmp(&b.lean.abs()));
        Ok(all)
    }

    /// The hands-free turn of rear wheel centre radius `radius` (m, positive to the right):
    /// by Newton's method from the guesses when any is given (a missing lean guess is
    /// upright, a missing steer guess the kinematic `atan(w/R)/cos(lam)`, turned by pi for
    /// the handlebar reversed), else looked up on the families — the one leaning least, on
    /// the handlebar `side` if given.
    pub fn find(
        &self,
        radius: f64,
        lean_guess: Option<f64>,
        steer_guess: Option<f64>,
        side: Option<Handlebar>,
    ) -> Result<SteadyTurn, BikeError> {
        if lean_guess.is_none() && steer_guess.is_none() {
            return self
                .at_radius(radius, side)?
                .into_iter()
                .next()
                .ok_or_else(|| {
                    InputError::InvalidOption {
                        reason: format!(
                            "no hands-free turn of radius {radius} m{} on the families",
                            match side {
                                Some(Handlebar::Forward) => " with the handlebar forward",
                                Some(Handlebar::Reversed) => " with the handlebar reversed",
                                None => "",
                            }
                        ),
                    }
                    .into()
                });
        }
        let p = self.parameters();
        let kinematic = (p.w / radius).atan() / p.lam.cos();
        let steer = steer_guess.unwrap_or(match side {
            Some(Handlebar::Reversed) => wrap_angle(kinematic + PI),
            _ => kinematic,
        });
        self.solve(radius, [lean_guess.unwrap_or(0.0), steer])
    }

    /// The zero-gravity hands-free turn (the infinite-speed limit K) at rear contact speed
    /// `speed` (m/s): by Newton's method from `guess = [lean, steer]` (rad) if given, else
    /// from the K ends of the families (gravity as set).
    pub fn find_zero_gravity(
        &self,
        guess: Option<[f64; 2]>,
        speed: f64,
    ) -> Result<SteadyTurn, BikeError> {
        let zero_g = self.clone().with_gravity(0.0)?;
        if let Some(g) = guess {
            return zero_g.solve_zero_gravity(g, speed);
        }
        let with_g = if self.gravity() > 0.0 {
            self.clone()
        } else {
            self.clone().with_gravity(self.parameters().g)?
        };
        let ends: Vec<[f64; 2]> = with_g
            .families(&FamilyOptions::default())?
            .iter()
            .flat_map(|f| f.ends.clone())
            .filter(|e| e.label == "K")
            .map(|e| [e.lean, e.steer])
            .collect();
        ends.iter()
            .find_map(|k| zero_g.solve_zero_gravity(*k, speed).ok())
            .ok_or_else(|| {
                InputError::InvalidOption {
                    reason: "no family of this bicycle ends at infinite speed: give a guess".into(),
                }
                .into()
            })
    }
}
