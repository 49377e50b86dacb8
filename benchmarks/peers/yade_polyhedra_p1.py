# SPDX-License-Identifier: GPL-3.0-or-later
# Scene P1 of the DEM code comparison: 500 regular octahedra (volume-equivalent diameter 1 mm,
# density 2650 kg/m3, friction 0.5) poured into a 10 x 10 mm box (walls at x, y = 0 and L, floor
# at z = 0, gravity 9.81 m/s2 along -z), time step 8.9 us (0.2 of the Rayleigh step of the
# volume-equivalent sphere at E = 1e7 Pa). One file of states (x y z qw qx qy qz per line, metres;
# quaternion body -> world, body frame = VERTS below) feeds both this script and bench_stepper's
# BM_PeerScenePolyhedraP1; a final state written by either can be fed back in (settled-bed runs).
#   generate: python3 yade_polyhedra_p1.py --generate INIT [SEED]
#   run:      yade -n -j1 -x yade_polyhedra_p1.py INIT NSTEPS FINAL
#   analyse:  python3 yade_polyhedra_p1.py --analyze FINAL      (bed height, packing fraction)
# Yade's polyhedra law (Law2_PolyhedraGeom_PolyhedraPhys_Volumetric) is volumetric: F_n = k_n x
# overlap volume with k_n = young / 2 (N/m3), k_s = young x poisson / 2 (N/m), and has no viscous
# term; grainpack's is Hertz-Mindlin (E = 1e7 Pa, nu = 0.3) on the penetration depth with
# restitution 0.5. YOUNG keeps Yade's overlaps near 1% of d (grainpack's: 0.04%; a stiffer k_n
# would need a smaller step), and Yade's local damping stands in for restitution.
import math, sys, time
import numpy as np

N, L, H = 500, 10.0e-3, 40.0e-3          # particles, box side, height of the insertion region [m]
RHO, MU, DT = 2650.0, 0.5, 8.9e-6
EDGE = (math.pi / 6 * 3 / math.sqrt(2)) ** (1 / 3) * 1e-3   # V = sqrt(2)/3 a^3 = pi/6 mm^3
C = EDGE / math.sqrt(2)                  # vertices at +-C on the axes (circumradius)
VERTS = np.array([[C, 0, 0], [-C, 0, 0], [0, C, 0], [0, -C, 0], [0, 0, C], [0, 0, -C]])
# Yade only. k_n = young / 2 = 5e9 N/m3: mean overlap depth about 1% of d in the settled bed
# (young = 1e9 gave 2.5%); k_s = k_n x poisson (N/m) is set to 2/7 of the normal stiffness of a
# face-to-face contact, k_n x face area, as the default 0.3 would give k_s = 1.5e9 N/m.
YOUNG, DAMPING = 1.0e10, 0.3
POISSON = 2 / 7 * math.sqrt(3) / 4 * EDGE ** 2


def rotation(q):
    w, x, y, z = q / np.linalg.norm(q)
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                     [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                     [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


def generate(path, seed):
    # Random sequential insertion with circumscribed spheres 2% apart: no two octahedra overlap.
    rng = np.random.default_rng(seed)
    pts, tries = [], 0
    while len(pts) < N:
        tries += 1
        p = rng.uniform([C, C, C], [L - C, L - C, H - C])
        if all(np.sum((p - q) ** 2) >= (2.04 * C) ** 2 for q in pts):
            pts.append(p)
    q = rng.normal(size=(N, 4))          # uniform random orientations
    q /= np.linalg.norm(q, axis=1)[:, None]
    np.savetxt(path, np.c_[np.array(pts), q], fmt='%.12e', header=f'P1 N={N} L={L} H={H} '
               f'edge={EDGE:.9e} seed={seed} tries={tries}; x y z qw qx qy qz')


def analyze(path):
    # z_top: median over 2d x 2d columns of the highest vertex; phi: solid fraction of the slab
    # 0 <= z <= z_top - 2d over the full cross-section (Monte Carlo inside each octahedron, whose
    # body-frame interior is |x| + |y| + |z| <= C).
    S = np.loadtxt(path, comments='#', ndmin=2)
    rng = np.random.default_rng(1)
    u = rng.uniform(-C, C, size=(60000, 3))
    u = u[np.abs(u).sum(axis=1) <= C][:20000]
    d, nb = 1e-3, int(round(L / 2e-3))
    tops, low = np.full((nb, nb), np.nan), []
    for s in S:
        R = rotation(s[3:7])
        top = (s[:3] + VERTS @ R.T)[:, 2].max()
        i, j = (min(nb - 1, max(0, int(s[k] / L * nb))) for k in (0, 1))
        tops[i, j] = np.nanmax([tops[i, j], top])
        low.append((s[2], R))
    z_top = np.nanmedian(tops)
    zb = z_top - 2 * d
    v = math.pi / 6 * d ** 3
    solid = sum(v * np.mean(z + u @ R[2] <= zb) for z, R in low)
    print(f'N={len(S)} z_top={z_top * 1e3:.3f}mm slab_top={zb * 1e3:.3f}mm '
          f'phi_bulk={solid / (L * L * zb):.4f} '
          f'mean_bed(N*V/L^2/z_top)={len(S) * v / (L * L * z_top):.4f}')


def run_yade(init, nsteps, final):
    from yade import log, polyhedra_utils, utils
    # Polyhedra_support warns "Unhandled switch case:0" for every pair without a cached separating
    # plane (hundreds per step); printing them would dominate the time.
    log.setLevel('Default', log.ERROR)
    mat = O.materials.append(PolyhedraMat(density=RHO, young=YOUNG, poisson=POISSON,
                                          frictionAngle=math.atan(MU)))
    S = np.loadtxt(init, comments='#', ndmin=2)
    q0 = []
    for s in S:
        # Yade recentres the vertices and picks its own body frame (principal axes), so hand it
        # world vertices and remember its frame to report orientations in ours.
        w = s[:3] + VERTS @ rotation(s[3:7]).T
        b = polyhedra_utils.polyhedra(O.materials[mat], v=[Vector3(*p) for p in w])
        O.bodies.append(b)
        q0.append(b.state.ori.conjugate())
    for ax, pos in ((0, 0.0), (0, L), (1, 0.0), (1, L), (2, 0.0)):
        O.bodies.append(utils.wall(pos, axis=ax, sense=0, material=mat))
    O.engines = [
        ForceResetter(),
        # verletDist defaults to 0 without spheres, which Yade warns is slow
        InsertionSortCollider([Bo1_Polyhedra_Aabb(), Bo1_Wall_Aabb()], verletDist=0.1e-3),
        InteractionLoop([Ig2_Polyhedra_Polyhedra_PolyhedraGeom(),
                         Ig2_Wall_Polyhedra_PolyhedraGeom()],
                        [Ip2_PolyhedraMat_PolyhedraMat_PolyhedraPhys()],
                        [Law2_PolyhedraGeom_PolyhedraPhys_Volumetric()]),
        NewtonIntegrator(damping=DAMPING, gravity=(0, 0, -9.81)),
    ]
    O.dt = DT
    t0, c0 = time.time(), time.process_time()
    O.run(nsteps, True)
    wall, cpu = time.time() - t0, time.process_time() - c0
    # Real polyhedra interactions include separated pairs (kept for their separating plane).
    depth = [i.geom.equivalentPenetrationDepth for i in O.interactions
             if i.isReal and i.geom.penetrationVolume > 0]
    with open(final, 'w') as f:
        f.write(f'# x y z qw qx qy qz (yade, scene P1 after {nsteps} steps)\n')
        for k, s in enumerate(S):
            b = O.bodies[k]
            q = b.state.ori * q0[k] * Quaternion(*s[3:7])   # back to the file's body frame
            # minieigen indexes a quaternion as [x, y, z, w]
            f.write('%.9e %.9e %.9e %.9e %.9e %.9e %.9e\n' % (*b.state.pos, q[3], q[0], q[1], q[2]))
    print(f'RESULT code=yade-{yade.config.version} N={len(S)} steps={nsteps} threads={O.numThreads} '
          f'wall_s={wall:.2f} cpu_s={cpu:.2f} us_per_pstep_cpu={cpu / (len(S) * nsteps) * 1e6:.3f} '
          f'contacts={len(depth)} mean_depth_rel={np.mean(depth) / 0.5e-3:.2e} '
          f'max_depth_rel={np.max(depth) / 0.5e-3:.2e} ke={utils.kineticEnergy():.3e}')
    analyze(final)


if sys.argv[1] == '--generate':
    generate(sys.argv[2], int(sys.argv[3]) if len(sys.argv) > 3 else 2024)
elif sys.argv[1] == '--analyze':
    analyze(sys.argv[2])
else:
    run_yade(sys.argv[1], int(sys.argv[2]), sys.argv[3])
    sys.exit(0)
