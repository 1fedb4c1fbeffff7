//! What a recording logs beside the trace's channels: the parts' meshes and poses, the beams'
//! links, and a contact run's per-beam channels, tip forces and events.

use super::*;

/// A time column of the recording's timeline at `times`, s.
pub(super) fn time_column(times: &[f64]) -> rerun::TimeColumn {
    rerun::TimeColumn::new_duration_secs(TIMELINE, times.iter().copied())
}

/// The parts: one mesh per node, coloured by material, posed over time at `samples`; and each
/// beam's link at its pivot on the shaft, turned by its deflection.
pub(super) fn log_parts(
    rec: &rerun::RecordingStream,
    g: &PartGeometry,
    trace: &Trace,
    samples: &[&Sample],
    times: &[f64],
) -> Result<(), RecordError> {
    let time = || time_column(times);
    let mesh = RobotMesh::build(g);
    let named = node_meshes(g, &mesh);
    for (i, (name, vertices)) in named.iter().enumerate() {
        let color = |m: u32| {
            let c = Material::ALL
                .iter()
                .find(|x| **x as u32 == m)
                .map_or([0.5; 3], |&x| crate::render::material_pbr(x).0);
            let srgb = |v: f32| (v.clamp(0.0, 1.0).powf(1.0 / 2.2) * 255.0) as u8;
            rerun::Color::from_rgb(srgb(c[0]), srgb(c[1]), srgb(c[2]))
        };
        let entity = if i < NODES.len() {
            format!("robot/{}", entity_name(name))
        } else {
            format!("robot/shaft/{}", entity_name(name))
        };
        rec.log_static(
            entity.as_str(),
            &rerun::Mesh3D::new(vertices.iter().map(|v| v.position))
                .with_vertex_normals(vertices.iter().map(|v| v.normal))
                .with_vertex_colors(vertices.iter().map(|v| color(v.material))),
        )
        .map_err(sdk)?;
    }
    for (name, parts) in NODES.iter() {
        if *name == "base" {
            continue;
        }
        let quats: Vec<rerun::Quaternion> = samples
            .iter()
            .map(|s| about_z(node_angle(parts, s)))
            .collect();
        rec.send_columns(
            format!("robot/{}", entity_name(name)),
            [time()],
            rerun::Transform3D::new()
                .with_many_quaternion(quats)
                .columns_of_unit_batches()
                .map_err(sdk)?,
        )
        .map_err(sdk)?;
    }
    // Each beam's link at its pivot on the shaft, turned by its deflection.
    let deflections = drawn_deflections(g, trace, samples);
    for i in 0..g.beams.count as usize {
        let p = g.beams.pivot(i as u32);
        let quats: Vec<rerun::Quaternion> = deflections.iter().map(|d| about_z(d[i])).collect();
        rec.send_columns(
            format!("robot/shaft/beam_{i}"),
            [time()],
            rerun::Transform3D::new()
                .with_many_translation(std::iter::repeat_n(
                    [p.x as f32, p.y as f32, 0.0],
                    samples.len(),
                ))
                .with_many_quaternion(quats)
                .columns_of_unit_batches()
                .map_err(sdk)?,
        )
        .map_err(sdk)?;
    }
    Ok(())
}

/// A contact run's per-beam channels (every `every`th sample), its tip forces as arrows at the
/// tips in contact, and its events as a log; returns how many events.
pub(super) fn log_contact(
    rec: &rerun::RecordingStream,
    g: &PartGeometry,
    trace: &Trace,
    ch: &crate::trace::ContactChannels,
    every: usize,
    times: &[f64],
) -> Result<usize, RecordError> {
    let time = || time_column(times);
    let mut events = 0;
    let headers = ch.headers();
    let idx: Vec<usize> = (0..trace.samples.len()).step_by(every.max(1)).collect();
    for (j, h) in headers.iter().enumerate() {
        rec.send_columns(
            format!("trace/{h}"),
            [time()],
            rerun::Scalars::new(idx.iter().map(|&k| ch.value(k, j)))
                .columns_of_unit_batches()
                .map_err(sdk)?,
        )
        .map_err(sdk)?;
    }
    // Tip forces as arrows at the tips in contact (the tip's centre, in the world).
    let z = PartGeometry::z(g.beams.center) as f32;
    for (n, &k) in idx.iter().enumerate() {
        let s = &trace.samples[k];
        let turn = glam::DVec2::from_angle(s.theta_shaft);
        let (mut origins, mut vectors) = (Vec::new(), Vec::new());
        for (i, b) in ch.beams_of(k).iter().enumerate() {
            if b.contact < 0.5 || b.force_mn() <= 0.0 {
                continue;
            }
            let tip = turn.rotate(g.beams.tip(i as u32, f64::from(b.deflection)));
            origins.push([tip.x as f32, tip.y as f32, z]);
            vectors.push([
                b.force[0] * FORCE_MM_PER_MN,
                b.force[1] * FORCE_MM_PER_MN,
                0.0,
            ]);
        }
        rec.set_duration_secs(TIMELINE, times[n]);
        rec.log(
            "robot/tip_forces",
            &rerun::Arrows3D::from_vectors(vectors).with_origins(origins),
        )
        .map_err(sdk)?;
    }
    for e in &ch.events.events {
        rec.set_duration_secs(TIMELINE, e.t_ms / 1000.0);
        let level = match e.kind {
            EventKind::Catch | EventKind::Release => rerun::TextLogLevel::INFO,
            EventKind::Backswing | EventKind::Overlap => rerun::TextLogLevel::WARN,
            EventKind::Slip | EventKind::Tunnel => rerun::TextLogLevel::ERROR,
        };
        let beam = e.beam.map_or("the shaft".into(), |b| format!("beam {b}"));
        rec.log(
            "events",
            &rerun::TextLog::new(format!(
                "{} {beam}: φ {:.2}°, force {:.3} mN, overlap {:.4} mm{}",
                e.kind,
                e.phi_deg,
                e.force_mn,
                e.overlap_mm,
                if e.kind == EventKind::Backswing {
                    format!(", {:.2}° back", e.back_deg)
                } else {
                    String::new()
                }
            ))
            .with_level(level),
        )
        .map_err(sdk)?;
        events += 1;
    }
    Ok(events)
}
