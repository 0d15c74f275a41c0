# Overlay of the synthetic test chain (tests/data/robots/test_chain6.urdf): joints j2 and j4
# flexible, the rest rigid; made-up values (a test fixture, not a robot). Units: SI.
name: test chain, 6 joints
urdf: test_chain6.urdf
gravity: [0.0, 0.0, -9.81]  # m/s^2, URDF base frame
joints:
  j1: {rigid: {motor_inertia: 0.0001, gear_ratio: 50}, link: {viscous: 0.5}}   # kg m^2, -, N m s/rad
  j2:
    flexible: {motor_inertia: 0.0002, gear_ratio: 100, stiffness: 4000, damping: 2.0}  # kg m^2, -, N m/rad, N m s/rad
    link: {viscous: 0.1, friction: {coulomb: 0.3}}                                 # N m s/rad, N m
    motor: {viscous: 1.0, friction: {coulomb: 1.2, breakaway: 1.5, stribeck_velocity: 0.02}, counts_per_rev: 2048}
    actuator: {limit: 2.0, unit: A, force_per_amp: 12.0}                           # A, N m/A (link side)
  slide1: {rigid: {}, link: {viscous: 20.0, resolution: 1.0e-6}}                 # N s/m, m/count
  j4:
    flexible: {motor_inertia: 0.00005, gear_ratio: 80, stiffness: 1500}
    motor: {viscous: 0.2}
  slide2: {rigid: {}}
  j6: {rigid: {}}
