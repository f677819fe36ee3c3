//! `moves.csv`: one row per move — pose, r, θ, the chosen obstacle, its Oi, the scores and the
//! new features found, the cumulative distance and time (the run's motion model), the explorer's belief about its own pose error, and which leg of a move
//! executed in legs the row is (`whole`, `first`, `continued`; see `Explorer::next_move`).

use super::MoveRecord;

/// The CSV text of a run's moves.
pub fn moves_csv(moves: &[MoveRecord]) -> String {
    let mut out = String::from(
        "move,scan,true_x,true_y,true_heading_deg,est_x,est_y,est_heading_deg,r_m,theta_deg,view_deg,obstacle_a,obstacle_b,oi,score,ij,io,ia,ip,candidates,new_features,collided,distance_m,time_s,area_seen_pct,obstacles_seen_pct,est_sigma_m,est_heading_sigma_deg,leg\n",
    );
    for m in moves {
        let part = |name: &str| m.decision.part(name);
        let opt = |v: Option<f64>| v.map(|v| format!("{v:.6}")).unwrap_or_default();
        let (a, b) = m
            .decision
            .obstacle
            .map(|(a, b)| (a.to_string(), b.to_string()))
            .unwrap_or_default();
        let mv = &m.decision.mv;
        out.push_str(&format!(
            "{},{},{:.4},{:.4},{:.3},{:.4},{:.4},{:.3},{:.3},{:.3},{:.3},{},{},{},{:.6},{},{},{},{},{},{},{},{:.4},{:.4},{:.3},{:.3},{:.4},{:.3},{}\n",
            m.index,
            u8::from(m.scan),
            m.true_pose.position.x,
            m.true_pose.position.y,
            m.true_pose.heading_rad.to_degrees(),
            m.estimated_pose.position.x,
            m.estimated_pose.position.y,
            m.estimated_pose.heading_rad.to_degrees(),
            mv.drive_m,
            mv.rotate_rad.to_degrees(),
            mv.turn_rad.to_degrees(),
            a,
            b,
            opt(part("Oi")),
            m.decision.score,
            opt(part("IJ")),
            opt(part("Io")),
            opt(part("Ia")),
            opt(part("Ip")),
            m.decision.candidates,
            m.new_features,
            u8::from(m.collided),
            m.distance_m,
            m.time_s,
            m.area_seen_pct,
            m.obstacles_seen_pct,
            m.position_sigma_m,
            m.heading_sigma_rad.to_degrees(),
            m.decision.leg.name()
        ));
    }
    out
}
