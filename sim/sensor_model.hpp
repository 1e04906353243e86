// The simulated sensors' error processes (report §3; digest §2–§6). Every field says its unit and
// where its default comes from; docs/accuracy.md discusses the choices against the report's table.
#pragma once

namespace plans::sim {

// Odometer (report §2: s1 slippage + s2 scale + s4 non-horizontal ≈ 1 % of distance, "constant or
// slowly varying"). The raw odometer reads true distance × (1 + e), e = bias + Markov + white slip,
// all about the NOMINAL scale (a physical odometer does not know the filter's corrections).
struct OdometerErrors {
  double bias_sigma = 0.007;         // constant part, fraction (1σ)
  double markov_sigma = 0.007;       // slowly varying part, fraction (1σ); 0.7 % ⊕ 0.7 % ≈ 1 %
  double markov_tau_s = 3600.0;
  double slip_white_sigma = 0.005;   // per 0.25 s step, fraction (track slippage, uncorrelated)
};

// Gyro (report §3).
struct GyroErrors {
  // GC: slowly varying bounded error, 1° (1σ) at low latitude growing as 1/cos(lat) (report text;
  // the table's 1.0° at 65°N disagrees — docs/accuracy.md).
  double gc_sigma_equator_deg = 1.0;
  // "Slowly varying": 12 h. With 1 h the pure-DR error near the pole is 3.2 km against the report's
  // 10.5 km, an easier gyro than the report's (docs/accuracy.md); 12 h gives 7.3 km.
  double gc_tau_s = 43200.0;
  // DG: drift ≈ 1°/h (1σ), slowly varying.
  double dg_drift_sigma_deg_per_h = 1.0;
  double dg_drift_tau_s = 36000.0;
  double misalignment_sigma_deg = 0.25;  // t1 after the survey-drive calibration (< 1°), constant
  double resolution_deg = 0.01;          // the CAN heading's resolution
};

// Flux valve (report §3.2, error model m1…m5).
struct FluxErrors {
  double field_variation_nt = 100.0;  // m1: typical hourly field variation, 1σ, nT → D error 100/H
  double variation_tau_s = 3600.0;
  double hard_iron_deg = 0.5;         // m3 residual after calibration, amplitude (random phase)
  double soft_iron_deg = 0.3;         // m2 residual after calibration, amplitude (random phase)
  double misalignment_deg = 0.3;      // m4 residual, 1σ constant
  // m5 dynamic gimbal error, white at 1 Hz: σ = U·S/H rad (report eq. 40's Rd before the 1/√N);
  // U chosen so that at 65°N (H ≈ 4 600 nT in 1985), 10 m/s, it adds 1° to the static and field-variation
  // errors (≈ 2.2° together: the report's 2.1°). The filter is told the same U (it is "determined by
  // experiment").
  double gimbal_nt_s_per_m = 8.0;
  // Static noise per sample (eq. 39 before the 1/√N): F·R/(H + F·R/π) rad with F·R = 140 nT.
  double static_field_noise_nt = 140.0;
};

// Barometer and map (report §3.3).
struct HeightErrors {
  double weather_sigma_pa = 1000.0;    // sea-level pressure wander, 1σ (≈ 85 m of height)
  double weather_tau_s = 302400.0;     // half a week
  double transducer_sigma_m = 10.0;    // white, per reading (< 15 m)
  double map_correlation_m = 60000.0;  // the map's error decorrelates over its ~60 km resolution;
                                       // its 1σ is the map's own 30 m + 10 % of height
};

// Satellite fixes (report §3.4–3.5).
struct FixErrors {
  // Transit: "5 or 6 satellites in ... circular polar orbits". Five, tracked one at a time
  // (sim::PassDetector), give the report's Fig. 9: a fix every 36–42 min at 65–75°N, 50 min at 60°N
  // (the report's §6.3 "~50 minutes (at 60 degrees latitude)") and 84–94 min at 0–30°N ("about once
  // every 90 minutes at low latitudes"); six give 34–37 min and 73–83 min (docs/accuracy.md).
  int satellites = 5;
  // "The dual channel fixes will have rms position errors of about 50 metres": the magnitude of an
  // error "random (uncorrelated) in direction" (report §3.4.1), i.e. 50 m radial, 50/√2 per axis.
  double transit_static_sigma_m = 50.0 / 1.4142135623730951;  // per axis, dual channel
  double transit_report_delay_s = 600.0;  // from closest approach to the receiver's report
  // The receiver's fix window of maximum elevation (transit::TransitModel's defaults): below 10° the
  // tropospheric error exceeds 15 m (report Fig. 10); near the zenith the cross-track position is
  // unobservable (transit.hpp). The receiver locks only on passes predicted inside it.
  double transit_min_elevation_deg = 10.0, transit_max_elevation_deg = 75.0;
  double gnss_sigma_per_hdop_m = 5.0;  // per axis
  double gnss_min_hdop = 0.8, gnss_max_hdop = 2.5;
  double gnss_velocity_sigma_mps = 0.1;
};

struct SensorModel {
  OdometerErrors odometer;
  GyroErrors gyro;
  FluxErrors flux;
  HeightErrors height;
  FixErrors fixes;
};

}  // namespace plans::sim
