-- Drive parameters of the flexible-joint Panda (thesis eqs. 2.10-2.12), read by
-- sim:robot("robots/panda/panda.urdf", { joints = "flexible" }). SI units.
--
-- K   joint stiffness, Nm/rad. Assumption: Franka does not publish it; 1e4 (joints 1-4) and
--     5e3 (joints 5-7) are the order of the DLR/KUKA LWR III harmonic-drive joints the thesis
--     cites (shared/reference/panda.md).
-- B   reflected rotor inertia, kg m^2: Franka's published figures for the FR3, the Panda's
--     successor (the Panda's own are not published) (panda.md).
-- D   spring damping, Nm s/rad, on (thetadot - qdot). Assumption: "a few Nm s/rad" (panda.md);
--     5 damps the stiff wrist modes (about 160 Hz) to a damping ratio near 0.5.
-- K_T, K_S  torque-loop gains of eq. 2.12. Assumption: K_T = 5 and K_S chosen for a damping
--     ratio of 0.7 of the loop with the link held, K_S = 2 * 0.7 * sqrt((1 + K_T) B / K).
-- friction_phi, friction_alpha  shape of Gaz et al. 2019's sigmoid friction (panda.md); its
--     level A_i is the URDF's <dynamics friction>. Friction acts only with { friction = true }.
return {
  defaults = { D = 5.0, K_T = 5.0 },
  joints = {
    panda_joint1 = { K = 10000, B = 0.605721456, K_S = 0.0267, friction_phi = 0.039533,  friction_alpha = 5.1181 },
    panda_joint2 = { K = 10000, B = 0.605721456, K_S = 0.0267, friction_phi = 0.025882,  friction_alpha = 9.0657 },
    panda_joint3 = { K = 10000, B = 0.462474144, K_S = 0.0233, friction_phi = -0.04607,  friction_alpha = 10.136 },
    panda_joint4 = { K = 10000, B = 0.462474144, K_S = 0.0233, friction_phi = 0.036194,  friction_alpha = 5.5903 },
    panda_joint5 = { K = 5000,  B = 0.205544064, K_S = 0.0220, friction_phi = 0.026226,  friction_alpha = 8.3469 },
    panda_joint6 = { K = 5000,  B = 0.205544064, K_S = 0.0220, friction_phi = -0.021047, friction_alpha = 17.133 },
    panda_joint7 = { K = 5000,  B = 0.205544064, K_S = 0.0220, friction_phi = 0.0035526, friction_alpha = 10.336 },
  },
  tau_rate_max = 1000,      -- Nm/s, Franka's published torque-rate limit (panda.md)
  limit_stiffness = 2e4,    -- Nm/rad, joint-limit stops. Assumption: stiff, but resolvable at 1 ms
  limit_dissipation = 0.5,  -- s/rad, Hunt-Crossley dissipation of the stops. Assumption
}
