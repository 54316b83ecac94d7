"""Independent oracle for rotating blade frequencies: Rayleigh-Ritz on Legendre polynomials.

Small free vibration of a rotating blade about its straight, undeformed
state, in the rotating frame, hub clamped, centrifugal terms in and Coriolis
terms out (the undamped symmetric problem). It is a test oracle for both
solvers and shares no code with solver_modal, solver_fem or compare: its own
energies (below), its own discretization (one polynomial of high degree per
smooth segment, joined by constraints, instead of Hermite-cubic finite
elements), and a second solution of the same equations by shooting
(strong_form_shooting.py) for checking. numpy and scipy only.

API
---
- ``table4_blade_frequencies(rotor_speed_rpm, collective_deg=0, delta3_deg=-15,
  n_modes=10, degree=20, outer_bearing_axis="hub", about_static_pitch=False,
  **overrides) -> BladeModes``: the paper's Table 4 blade (below). Overrides
  are ``Table4Blade`` fields (inch, lb, s), e.g.
  ``yoke_chord_stiffness_scale=0.4``, ``beam_stiffness_scale=1e3`` (every EI
  and GJ), ``bearing_lateral_stiffness_lb_per_in``,
  ``bearing_rotational_stiffness_in_lb_per_rad``,
  ``pitch_link_stiffness_lb_per_in``; an unknown name raises TypeError.
- ``rotating_cantilever_modes(RotatingCantilever, rotor_speed_rad_per_s)``: a
  uniform cantilever (consistent units), optional hub offset, anisotropic
  bending, section inertias, constant pitch plus linear twist.
  ``rotating_cantilever_static_coning(beam, speed, precone_rad)``: its
  static flattening under precone (a one-column ModeShapes).
- ``BladeModes`` (a NamedTuple, lowest mode first): ``frequencies_hz``
  (negative where omega^2 < 0), ``labels`` ("flap 1", "lag 1", "torsion 1",
  "flap 2", ... numbered within each family), ``families``,
  ``kinetic_energy_shares`` (modes x [flap, lag, torsion], summing to 1: the
  kinetic energy q^T M q split by field, w with its flap rotary inertia, v
  with its lag rotary inertia, phi; the small v-w rotary-inertia cross term
  of twisted sections split evenly; the family is the largest share),
  ``shapes`` (``shapes.evaluate(member, x, field, derivative=0)`` ->
  (len(x), n modes); members "yoke" and "cuff_blade" for Table 4, "beam"
  for a cantilever; fields v, w, phi). Shapes are mass-normalized
  (q^T M q = 1, in lb-s^2-in for Table 4) and signed so that the dominant
  field's largest excursion is positive.
- ``static_preload_estimate(...)``: the size of what the straight-state
  linearization leaves out (below). ``pitch_link_geometry(...)``: horn and
  link at a collective (and precone).
- ``table4_static_coning(rotor_speed_rpm, precone_deg, collective_deg=0,
  delta3_deg=-15, degree=20, outer_bearing_axis="hub", unconed_loads=False,
  **overrides) -> StaticConing``: the static flattening of the preconed
  blade under the centrifugal field, hub and swashplate held (below,
  "Precone"): tip flap, slope, hub-frame coning, tip height, horn pitch, tip
  twist, link force, and the deflection (a one-column ModeShapes).

Frame and signs (the design document's hub frame): x along the span from
the hub centre (the pitch axis, straight and radial), y toward the leading
edge, z upstream (flap up); the rotor turns about +z, so the blade moves
toward +y. Fields: lag v (+y, lead; the design document's named lag
coordinate, positive opposite to rotation, is -v), flap w (+z), elastic twist
phi (about +x, nose up: turns y toward z). A section's small rotation is
theta = (phi, -w', v') about (x, y, z) (Euler-Bernoulli: the section stays
normal to the axis). Section angle alpha(x): the principal axes' angle from
the hub axes, nose up; eta (chord) = (0, cos a, sin a), zeta (thickness) =
(0, -sin a, cos a).

Energies
--------
Per length: m mass; EI_f about the chord axis eta, EI_c about the thickness
axis zeta; GJ; I_f = int zeta^2 dm (about the chord line), I_c = int eta^2 dm
(about the thickness axis); section centre of mass, tension centre and
elastic axis on the x axis. In hub axes the bending stiffness and the
section second moments of mass are

    D_yy = EI_f c^2 + EI_c s^2,  D_zz = EI_f s^2 + EI_c c^2,  D_yz = (EI_f - EI_c) s c
    S_yy = I_c c^2 + I_f s^2,    S_zz = I_f c^2 + I_c s^2,    S_yz = (I_c - I_f) s c

(c, s = cos alpha, sin alpha). The curvature change is theta' in section
axes (kappa_eta = -w'' c + v'' s, kappa_zeta = w'' s + v'' c), and

    U = 1/2 int [ D_zz v''^2 + D_yy w''^2 - 2 D_yz v'' w''  + GJ phi'^2 ] dx
    V_cf = 1/2 int [ T (v'^2 + w'^2) - m Omega^2 v^2
                     - Omega^2 S_zz w'^2 - c_p Omega^2 S_yz w' v'
                     + Omega^2 (I_c - I_f) cos(2 alpha) phi^2 ] dx
    T_kin = 1/2 int [ m (v.^2 + w.^2) + S_yy v.'^2 + S_zz w.'^2 + 2 S_yz v.' w.'
                      + (I_f + I_c) phi.^2 ] dx

plus the discrete springs (bearings, pitch link) 1/2 k stretch^2. Origin of
the centrifugal terms: V_cf = -1/2 Omega^2 int (X^2 + Y^2) dm over the
deformed positions (Omega about z). (1) Inextensional axis: a member's axial
displacement is its foreshortening -1/2 int (v'^2 + w'^2) from where it is
held axially; its work against the centrifugal load, integrated by parts,
is int T (v'^2 + w'^2) / 2 with T(x) the member's own axial force computed
a priori (for a cantilever T = int_x^R m Omega^2 xi dxi). (2) In-plane
displacement moves mass away from the axis: -m Omega^2 v^2 / 2. (3) The
section's own points: the rotated inertia tensor J(theta) = R J_0 R^T gives
-1/2 Omega^2 e_z.(J(theta) - J_0) e_z; flap rotation tilts the section's
thickness into the span (-Omega^2 S_zz w'^2 / 2), lag rotation is about
the spin axis and gives nothing, torsion gives the propeller moment's
stiffness +Omega^2 (I_c - I_f) cos 2 alpha phi^2 / 2, and to first order the
steady propeller moment M_x = -Omega^2 S_yz (nose down for alpha > 0).

Second-order choices, and why they do or do not matter here:
- The section rotation is parametrized by its rotation vector theta (R =
  exp[theta x]) with phi its x component, and theta = (phi, -w', v') is used
  at first order. Another parametrization (Euler angles, or phi defined
  from the deformed triad) differs at second order by +-theta_y theta_z / 2
  in the x component. Such a change moves the Hessian only through terms
  (first-order load) x (second-order kinematics); the one first-order load
  of the section terms is the propeller moment, so the choice sets c_p = 1
  (rotation vector) against 0 or 2. At an equilibrium the Hessian would not
  depend on it; here the straight state is not one (twisted sections carry
  the propeller moment), and the choice moves the Table 4 frequencies by at
  most 1.1e-6 (static_preload_estimate, 742 RPM, 0 and 20 deg).
- The curvatures and the twist rate are linear in theta'. Their
  second-order parts multiply steady bending moments and torque, zero at the
  reference (no trapeze effect: Table 4 gives no tensile radius of gyration,
  and the design document includes "nothing else").
- Springs: the bearings' lateral springs are isotropic (k_y = k_z) and so are
  their rotational springs, so their first-order stretches do not depend on
  the spring axes; the pitch link is unstrained at the reference (below), so
  its second-order stretch does no work.
- The outer bearing is axially rigid and carries the cuff's and blade's
  centrifugal force F (1066 lb at 742 RPM) into the yoke tip. The direction
  of that rigidity is a second-order choice that F makes matter: rigid along
  hub x (default "hub": spring axes fixed in the hub frame) gives no extra
  term; rigid along an axis turning with the yoke tip (or with the
  cuff) adds F (v' dv + w' dw) at 7.5 in (dv, dw the bearing's relative
  displacements, slopes of that body), which stiffens lag 1 by 0.27% (0.23%),
  flap 1 by 0.06% (0.05%) and flap 3 by 0.11% (0.01%). The solvers must
  share this convention (it is not stated in the paper); both alternatives
  are options (outer_bearing_axis="yoke" / "cuff").

The Table 4 blade (dual load path)
----------------------------------
Sources: paper Tables 1, 2 and 4 and the text around them, and the design
document's conventions of the elastic stage and the pitch link, copied here.
- Yoke 0 - 7.5 in, clamped at the hub centre (v = v' = w = w' = phi = 0),
  EI_f linear 36,000 -> 5,040 lb-in^2, EI_c linear 288,000 -> 100,800,
  GJ 1.008e7; it does not feather (alpha = 0, principal axes fixed to the
  hub), the only anisotropic member.
- Cuff 2.5 - 7.5 in (EI 1.728e6 flap and chord, GJ 1.008e9) and blade 7.5 -
  48 in (EI 1.44e7, GJ 1.008e9) form one continuous beam "cuff_blade"
  (v, v', w, w', phi continuous at 7.5 in); cuff untwisted at alpha =
  theta_c; blade alpha = theta_c + 15 deg - 40 deg (x / 48 - 0.75) (Table 1),
  so the section angle jumps by 38.75 deg at 7.5 in.
- Mass 0.06 lb/in weight (mass = weight / 386.0886 in/s^2) from the hub
  centre to the tip; 0.03 lb/in each on yoke and cuff in 2.5 - 7.5 in.
  Section inertias I_f = 1.1e-5, I_c = 2.0e-4 lb-s^2 (per inch) along the
  whole span, halved on yoke and on cuff in 2.5 - 7.5 in.
- Axial forces (inextensional, a priori; m the 0.06 lb/in mass per length):
  blade T = m Omega^2 (48^2 - x^2) / 2; cuff (axially free at the inner
  bearing, so compressed by its own centrifugal force)
  T = -(m/2) Omega^2 (x^2 - 2.5^2) / 2; yoke outboard of 2.5 in
  T = (m/2) Omega^2 (7.5^2 - x^2) / 2 + F, F = (m/2) Omega^2 (7.5^2 -
  2.5^2) / 2 + m Omega^2 (48^2 - 7.5^2) / 2 (the outer bearing's load);
  yoke inboard of 2.5 in T = m Omega^2 (48^2 - x^2) / 2 (everything).
- Bearings (Table 2), cuff_blade relative to yoke: inner at 2.5 in axially
  free, k_y = k_z = 90,000 lb/in on the relative v and w; outer at 7.5 in
  axially rigid (through the axial forces above), the same lateral springs;
  both 57.296 in-lb/rad on each relative rotation (phi, w', v').
- Pitch horn and link (Table 4: 558.33 lb/in; paper text: horn point 0.7 in
  spanwise, 2.6 in chordwise on the trailing-edge side, swashplate end 12 in
  below the hub plane, link parallel to the shaft at zero collective). For a
  nominal delta3 the horn point at zero collective is x_h = r sin(-delta3),
  y_h = -r cos(delta3), z_h = 0, r = sqrt(0.7^2 + 2.6^2) (on the circle
  about the shaft through the paper's point; -15 deg sits 0.0031 in from
  it). The horn is rigid and massless from the cuff node at 2.5 in and turns
  with the cuff about x: at collective theta_c the horn point is
  P = (x_h, y_h cos theta_c, y_h sin theta_c) and the arm a = P - (2.5, 0, 0).
  The swashplate end moves along the shaft only, to S = (x_h, y_h, z_s) with
  |P - S| = 12 in: z_s = y_h sin theta_c - sqrt(144 - y_h^2 (1 - cos theta_c)^2),
  so the link is unstrained at theta_c with no deflection. Its unit direction
  e = (P - S) / 12 has e_x = 0, and its first-order stretch is the horn
  point's displacement along it, u + theta x a at the cuff node:

      stretch = e_y (v + a_x v') + e_z (w + a_x w') + (e_z a_y - e_y a_z) phi

  (theta = (phi, -w', v'); the axial displacement, second order, has no
  part because e_x = 0). At zero collective, e = (0, 0, 1): stretch =
  w + a_x w' + y_h phi, so a rigid flap beta about the hub centre
  (w = 2.5 beta, w' = beta) stretches it by x_h beta and the held link gives
  the pitch-flap coupling phi = -tan(delta3) beta. At 30 deg of collective the
  pitch arm e_z a_y - e_y a_z gives 0.724 of the zero-collective control
  stiffness and delta3 = -17.47 deg (the design document: about 0.72 and
  -17.5 deg).

The straight state is not the static equilibrium
------------------------------------------------
The oracle linearizes about the straight, undeformed blade at theta_c and
drops the first-order loads there: the twisted sections' propeller moment
and, for theta_c != 0, the bearing rotational springs preloaded by theta_c
(unstrained at zero collective); the link is unstrained by construction.
static_preload_estimate measures what this leaves out, 742 RPM, delta3 -15:

    effect (largest relative frequency shift, lowest 6 modes)     0 deg        20 deg
    static pitch at the horn (linear, K q = -f), deg              -0.238       -1.133
    static link force, lb                                          5.56         24.7
    re-linearized at the deflected section angles and horn:
        torsion 1                                                 2.6e-5       7.8e-3
        every other mode                                          2.0e-5       1.6e-4
    rotation parametrization, c_p = 0 or 2                        5.0e-7       1.1e-6
    bearing preload term +-(M_0/2)(a x b)_x (a, b yoke and cuff
        rotation, M_0 = 57.296 theta_c)                           0            3.4e-7

The one that matters is the pitch deflection at collective: the blade
pitches 1.13 deg nose down at 20 deg, which shortens the horn's swing arm
and raises torsion 1 by 0.78% (94.562 -> 95.296 Hz). A solver that
linearizes about its static equilibrium includes it; about_static_pitch=True
applies this part (section angles and horn turned by the static pitch
deflection, swashplate end held). Left out even then: the link preload's
geometric stiffness (F/L = 2 lb/in at 20 deg, against 558 lb/in), the static
bending under the link force, and the third-order terms.

Other things left out, and their size: Coriolis terms (by definition of the
problem; about the straight state they reduce to the section gyroscopic
terms); axial elasticity (inextensional; with the design assumption EA =
1e8 lb the stretch T/EA <= 1.1e-5 changes tension and radii by that order);
shear deformation (Euler-Bernoulli); gravity; the hub and swashplate motion
(held).

Precone
-------
The design document's convention: the precone beta is applied at the hub
centre to the whole blade (yoke, cuff, blade), positive upstream. The
undeformed blade is the straight one turned by beta about the hub's -y; in
hub axes its span axis is x' = (c, 0, s), its flap direction z' = (-s, 0, c),
y' = y (c, s = cos beta, sin beta; coned_axes). The pitch axis, the yoke's
principal axes and the horn are coned with it; the swashplate end stays
directly below (hub -z) the zero-collective horn point, moved along the
shaft at a collective so that the link is unstrained. RitzModel.precone_rad
measures every field in the coned frame (x along x', v along y', w along
z', phi about x') and changes the energies as follows, each from V_cf =
-1/2 Omega^2 int (X^2 + Y^2) dm:

(1) Axis points sit at X = (x + u) c - w s, Y = v from the shaft, so
X^2 + Y^2 = x^2 c^2 + 2 x u c^2 - 2 x w s c + w^2 s^2 + v^2 + O(3). The
foreshortening u gives the tension term with T scaled by c^2 (the axial
part of the centrifugal load; so is the outer bearing's axial force, the
per_speed2 products). -2 x w s c is a first-order load, +Omega^2 s c
int m x w dx in V_cf: the normal component -m Omega^2 x s c of the
centrifugal force per length, toward the plane of rotation (the blade
flattens). w^2 s^2 is a softening, -m Omega^2 s^2 w^2 / 2 in V_cf (flap up
moves mass toward the shaft; the normal force grows with w). The terms
dropped, u w s c and u^2, are of third and fourth order.

(2) Section points: the section term is 1/2 Omega^2 p.S.p + const with S the
section second moments (S_yy, S_yz, S_zz above, now in coned axes) and p =
R(theta)^T n, n = (s, 0, c) the shaft direction in coned axes, R =
exp[theta x]. To second order (S_yy - S_zz = (I_c - I_f) cos 2 alpha):

    first order:   Omega^2 [ c^2 S_yz phi - s c S_yz v' - s c S_zz w' ]
    second order:  1/2 Omega^2 [ c^2 (S_yy - S_zz) phi^2 + s^2 S_yy v'^2
                     - (c^2 - s^2) S_zz w'^2 + (2 s^2 - c_p c^2) S_yz v' w'
                     + (S_zz - 2 S_yy) s c phi v' - 3 s c S_yz phi w' ]

beta = 0 gives the terms above. c_p stays on the c^2 part of v' w', where
the propeller moment c^2 S_yz phi meets the parametrization's theta_y
theta_z / 2; the new first-order moments (s c S) also meet second-order
parts of theta_y, theta_z that another parametrization would change, an
O(beta S) change of the Hessian and an O(beta^2 S / (m R^2)) one of the
static deflection; the rotation vector is used.

(3) The link: parallel to the shaft at zero collective, so e = (s, 0, c) in
coned axes, tilted by beta from the coned flap direction. Its first-order
stretch e.(u + theta x a) gains e_x (theta x a)_x = -e_x (a_y v' + a_z w')
(the cuff's own axial displacement is second order and the link unstrained
at the reference): at zero collective c (w + a_x w' + y_h phi) - s y_h v'.
A rigid turn psi of the cuff about the shaft (phi = s psi, v' = c psi, v =
c psi x) moves the horn point normal to the link: zero stretch, exactly
because of the tilt term. The bearings are coned with yoke and cuff, so
their relative motions are unchanged.

table4_static_coning solves K(beta) d = -f(beta): K the full stiffness at
the coned, undeformed reference, f the first-order loads precone creates
(the normal force, the section moments -s c S_yz v' and -s c S_zz w', the
propeller moment's change (c^2 - 1) S_yz phi), so d = 0 without precone and
at Omega = 0. The loads present without precone (propeller moment, bearing
pitch springs preloaded by the collective) are static_preload_estimate's;
unconed_loads adds them. Linear theory: d is exact to first order and its
errors are O(beta^2, slope^2). Sizes, Table 4 at 742 RPM (precone 5 deg
unless stated; test_oracle_precone.py):
- the O(beta^2) stiffness changes (tension c^2, softening s^2) make the
  flattening grow as d / (s c) = d_0 (1 + 1.64 beta^2): 0.31% at 2.5 deg,
  1.26% at 5 deg (a rigid blade's centrifugal flap stiffness falls like
  cos 2 beta: 2 x its centrifugal share, 1.69);
- the O(beta) ones, each removed alone: the section cross terms move the
  tip flap and slope by 4e-5 and the horn pitch by 1.4e-3 (2.8e-3 at 40 deg
  collective), the link tilt by 2e-7 and 2.7e-4; both move the tip lag v by
  20% to 70%, but v is only 5e-4 in, set by such weak couplings;
- the section inertias as a whole: tip flap 2.3e-4, horn pitch 1%;
- the nonlinear terms, estimated on a rigid blade on a flap spring that
  flattens by the same 85%: its exact flattening is 0.20% (2.5 deg) and
  0.79% (5 deg) smaller than its linearized one.
A solver's static state at beta less its state at zero precone (both with
the unconed loads; so does the oracle with unconed_loads) differs from d by
those loads' response to the O(beta) stiffness changes: 2.5e-5 of the tip
flap and slope, 1.0e-3 of the horn pitch and 1.1e-3 in of tip lag at
collective 0; 2.7e-3, 5.4e-3 and 8.4e-3 in at 40 deg, where the unconed
loads pitch the blade 2.9 deg nose down.

Table 4 blade, 742 RPM, delta3 -15 deg (degree 20; tip coning in the hub
frame, precone + atan w'(R); horn pitch nose up):

    precone  collective  w(R)       w'(R)        tip coning  horn pitch  link force
    deg      deg         in         rad          deg         deg         lb
    2.5       0          -1.713745  -0.0371873   0.3703059   0.8663899   0.8693439
    2.5      40          -1.713534  -0.03718256  0.3705772   1.086885    0.9118205
    5.0       0          -3.446740  -0.07479324  0.7226273   1.742826    1.757724
    5.0      40          -3.446647  -0.07479107  0.7227508   2.009224    1.706608

The soft yoke gives way: the tip tangent keeps 15% of the precone (a rigid
blade on a spring of the same flap 1 frequencies keeps (5.454 / 13.812)^2 =
16%). The cuff pitches nose up: the horn point, inboard of where the yoke
bends, rises as the cuff flaps down, and the link holds it. The tip twist
relative to the horn station is below 3e-6 deg (GJ 1e9 lb-in^2).

Discretization
--------------
Each member is split where a property jumps (Table 4: yoke at 2.5 in, cuff /
blade at 7.5 in); on each segment x = x_a + (1 + s) h / 2, s in [-1, 1], v
and w are expanded in 1, s and the double integrals from -1 of the Legendre
polynomials P_0 .. P_{n-2} (so v'' is a Legendre series and the bending
stiffness of a uniform segment is diagonal), phi in 1 and the integrals of
P_0 .. P_{n-1}; n = 20 by default. The energies are integrated by
Gauss-Legendre quadrature with n + 24 points (exact for the polynomial
parts; the trigonometric section angles are entire functions). Clamp and
continuity (v, v', w, w', phi) are linear constraints C q = 0, removed
through the null space of C on an equilibrated basis; the bearings and the
link are rank-one stiffnesses. The eigenproblem is solved as M y = mu K y
for the largest mu = 1 / omega^2, which keeps the lowest modes to full
relative precision despite the 4e12 spread of the Ritz spectrum (Table 4,
degree 20; the direct form K y = omega^2 M y moves its first mode by 3e-8).
Convergence is spectral: at 742 RPM degree 10 -> 14 changes the lowest ten
frequencies by 3.7e-7, 14 -> 18 by 2e-11, 18 -> 30 by < 4e-11; one
evaluation takes about 0.1 s.

Verification (the test_*.py files beside this module)
------------------------------------------------------
Uniform cantilevers: the exact bending roots (beta_n L = 1.875104,
4.694091, 7.854757) and torsion roots (2n - 1)(pi/2) sqrt(GJ / (I_p L^2))
to 1e-10; the rotating flap table of Wright, Smith, Thresher and Wang
(1982, J. Appl. Mech. 49; Bir 2009, AIAA 2009-1035, Table 3a) within half a
unit of its fourth significant digit (largest difference 5.2e-4); omega_lag^2
= omega_flap^2 - Omega^2 (isotropic, untwisted, no section inertia) and
omega^2 = ((2n-1) pi / 2L)^2 GJ / I_p + Omega^2 (I_c - I_f) cos 2 alpha / I_p
(uniform torsion at constant pitch) to 1e-10. A twisted (-45 deg),
anisotropic (EI_c = 5 EI_f), pitched, hub-offset beam with rotary inertia
at lambda = 4: Ritz and shooting agree to 1e-9 (measured 1e-13). Table 4:
the tables below, convergence, the stiff-structure limits (rigid feathering
hand formula; a hand-built rigid cuff/blade on its bearings and link; with
rigid bearings, the merged single beam), stiffness scaling, the link
geometry against the design document's numbers, the paper's soft in-plane
statement at 40% yoke chord stiffness, and the straight-state estimates.
Precone (test_oracle_precone.py): no deflection at Omega = 0 or without
precone, Omega^2 scaling at low speed; a uniform cantilever's flattening
against scipy's collocation of the strong form (1e-9, measured 3e-13); a
twisted, pitched, anisotropic, hub-offset cantilever with large section
inertias at 10 deg precone against shooting on the Euler-Lagrange
equations whose section terms come from the rotation's matrix products
(1e-9, measured 6e-13); the link's first-order stretch against its exact
length under rigid cuff motions (1e-13) and the zero stretch of a turn
about the shaft; Table 4: convergence, the sin b cos b scaling and its
b^2 term, the rigid-blade estimates, the table above, and the difference
of full static states.

Table 4 blade at 742 RPM (12.367 Hz), delta3 -15 deg, degree 20
---------------------------------------------------------------

    mode         collective 0            collective 20 deg
                 Hz          /rev        Hz          /rev
    flap 1       13.812250   1.1169      13.806070   1.1164
    lag 1        15.875624   1.2837      15.879292   1.2840
    torsion 1   101.221876   8.1851      94.561582   7.6465
    flap 2      259.623835  20.9938     259.313097  20.9687
    lag 2       317.649145  25.6859     318.083735  25.7211
    flap 3      594.247793  48.0524     592.844131  47.9389
    lag 3       843.274493  68.1893     845.938205  68.4047
    flap 4     1149.271551  92.9330    1145.957851  92.6651

Largest kinetic-energy share of each mode >= 0.994. Torsion 1 is the
cuff/blade feathering on the link (its rigid-body limit, every EI, GJ and
bearing lateral stiffness x 1e4, is within 1.0e-5 of the hand formula
omega^2 = (k_link a^2 + 2 k_theta + Omega^2 int (I_c - I_f) cos 2 alpha) /
int (I_f + I_c)); it is 3.3% below that limit because the horn point's
support (bearing, yoke) gives. With only the beams stiffened (every EI and
GJ x 1e6) the five lowest modes approach a hand-built rigid cuff/blade on
the Table 2 bearings and the link (a flap and a lag mode near 83 Hz, another
pair near 1640 Hz, feathering) to 1.3e-4, shrinking like 1 / scale; the
test builds that 5 x 5 model. The yoke does not feather and cuff and blade
are isotropic, so collective reaches flap and lag only through the link
direction and the section inertias.

Fan (collective 0), Hz; percent of 742 RPM:

      %   flap 1     lag 1      torsion 1   flap 2      lag 2
      0    5.45368   15.64364   100.48867   254.05048   316.22357
     10    5.59999   15.64601   100.49635   254.11043   316.23788
     20    6.01754   15.65313   100.51935   254.28970   316.28079
     30    6.65526   15.66496   100.55751   254.58659   316.35230
     40    7.45657   15.68147   100.61062   254.99835   316.45237
     50    8.37429   15.70263   100.67836   255.52127   316.58095
     60    9.37389   15.72838   100.76035   256.15079   316.73799
     70   10.43145   15.75863   100.85618   256.88170   316.92342
     80   11.53061   15.79332   100.96537   257.70826   317.13715
     90   12.66016   15.83235   101.08744   258.62439   317.37909
    100   13.81225   15.87562   101.22188   259.62384   317.64915
    110   14.98132   15.92303   101.36819   260.70028   317.94718
    120   16.16358   15.97421   101.52590   261.84752   318.27308

Flap 1 and lag 1 cross near 118% (they veer, coupled weakly by the twisted
sections' inertia); at 120% lag 1 is the lower (15.974 Hz). The lag mode at
yoke chord stiffness x 0.4 is soft in-plane (0.85/rev), at x 0.6 stiff
(1.02/rev), as the paper's Fig. 14 text says.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, replace
from typing import NamedTuple

import numpy as np
import scipy.linalg
from numpy.polynomial import legendre

FIELDS = ("v", "w", "phi")
"""Displacement fields of a beam member: lag v (+y, toward the leading edge),
flap w (+z, upstream), elastic twist phi (about +x, nose up)."""

FAMILIES = ("flap", "lag", "torsion")

Profile = Callable[[np.ndarray], np.ndarray]


def constant(value: float) -> Profile:
    """A spanwise property with the same value everywhere."""
    return lambda x: np.full(np.shape(x), float(value))


def linear(x_start: float, value_start: float, x_end: float, value_end: float) -> Profile:
    """A spanwise property varying linearly from value_start at x_start to value_end at x_end."""
    slope = (value_end - value_start) / (x_end - x_start)
    return lambda x: value_start + slope * (np.asarray(x, dtype=float) - x_start)


@dataclass(frozen=True)
class Segment:
    """A piece of a beam member on which every property is smooth (consistent units).

    section_angle_rad is the angle of the section principal axes from the hub
    axes (nose-up positive: turns +y toward +z); flap stiffness and flap
    section inertia are about the chord (eta) axis, chord ones about the
    thickness (zeta) axis. axial_force_per_speed2 is the axial force N(x)
    (tension positive) divided by Omega^2, computed a priori.
    """

    member: str
    x_start: float
    x_end: float
    mass_per_length: Profile
    flap_stiffness: Profile
    chord_stiffness: Profile
    torsion_stiffness: Profile
    flap_section_inertia: Profile
    chord_section_inertia: Profile
    section_angle_rad: Profile
    axial_force_per_speed2: Profile


@dataclass(frozen=True)
class PointTerm:
    """coefficient * (d/dx)^derivative of a member's field at station x."""

    coefficient: float
    member: str
    x: float
    field: str
    derivative: int = 0


@dataclass(frozen=True)
class Spring:
    """A discrete spring of energy stiffness * stretch^2 / 2, stretch = sum of its terms."""

    stiffness: float
    terms: tuple[PointTerm, ...]


@dataclass(frozen=True)
class Product:
    """A discrete energy coefficient * a * b (times Omega^2 if per_speed2), a and b sums of point terms.

    Second-order terms of steady loads (a preload times a product of small
    motions). A per_speed2 coefficient is an axial centrifugal force over
    Omega^2 (scaled by cos^2 beta under precone, like the tension).
    """

    coefficient: float
    a: tuple[PointTerm, ...]
    b: tuple[PointTerm, ...]
    per_speed2: bool = False


@dataclass(frozen=True)
class RitzModel:
    """Members as segment chains, discrete springs and products, linear constraints (each a sum of terms = 0).

    slope_product_factor multiplies the section term -Omega^2 S_yz w' v' / 2
    (1: the section rotation parametrized by its rotation vector; see the
    module docstring for why another parametrization changes it).
    precone_rad: every member coned by beta about the hub centre (positive
    upstream); x, v, w, phi are then measured in the coned frame and the
    segments' axial forces are those of the straight blade (the assembly
    scales them by cos^2 beta; see "Precone" in the module docstring).
    """

    segments: tuple[Segment, ...]
    springs: tuple[Spring, ...] = ()
    products: tuple[Product, ...] = ()
    constraints: tuple[tuple[PointTerm, ...], ...] = ()
    slope_product_factor: float = 1.0
    precone_rad: float = 0.0


# --- polynomial bases ------------------------------------------------------


def _bending_basis_legendre_coefficients(degree: int) -> np.ndarray:
    """Rows: 1, s, then the double integrals from -1 of P_0 .. P_{degree-2} (Legendre coefficients)."""
    rows = np.zeros((degree + 1, degree + 1))
    rows[0, 0] = 1.0
    rows[1, 1] = 1.0
    for k in range(2, degree + 1):
        unit = np.zeros(k - 1)
        unit[-1] = 1.0
        integral = legendre.legint(unit, m=2, lbnd=-1)
        rows[k, : integral.size] = integral
    return rows


def _torsion_basis_legendre_coefficients(degree: int) -> np.ndarray:
    """Rows: 1, then the integrals from -1 of P_0 .. P_{degree-1} (Legendre coefficients)."""
    rows = np.zeros((degree + 1, degree + 1))
    rows[0, 0] = 1.0
    for k in range(1, degree + 1):
        unit = np.zeros(k)
        unit[-1] = 1.0
        integral = legendre.legint(unit, m=1, lbnd=-1)
        rows[k, : integral.size] = integral
    return rows


class _Basis:
    """Basis function values and x-derivatives on one segment."""

    def __init__(self, degree: int, x_start: float, x_end: float):
        self.degree = degree
        self.x_start = x_start
        self.x_end = x_end
        self.half_length = 0.5 * (x_end - x_start)
        bending = _bending_basis_legendre_coefficients(degree)
        self.rows = {"v": bending, "w": bending, "phi": _torsion_basis_legendre_coefficients(degree)}
        self._derivative_rows = {}

    def local(self, x):
        return (np.asarray(x, dtype=float) - self.x_start) / self.half_length - 1.0

    def values(self, field_name: str, x, derivative: int = 0) -> np.ndarray:
        """(n points, degree + 1) matrix of d^k basis / dx^k at stations x."""
        key = (field_name, derivative)
        if key not in self._derivative_rows:
            rows = self.rows[field_name]
            for _ in range(derivative):
                rows = legendre.legder(rows, axis=1)
            self._derivative_rows[key] = rows
        rows = self._derivative_rows[key]
        s = np.atleast_1d(self.local(x))
        return legendre.legvander(s, rows.shape[1] - 1) @ rows.T / self.half_length**derivative


# --- assembly --------------------------------------------------------------


class _Assembly:
    """Stiffness, mass and constraint matrices of a RitzModel at one rotor speed and degree."""

    def __init__(self, model: RitzModel, speed_rad_per_s: float, degree: int, quadrature_extra: int = 24):
        self.model = model
        self.degree = degree
        n_field = degree + 1
        self.n_per_segment = 3 * n_field
        n = self.n_per_segment * len(model.segments)
        self.n_dof = n
        self.bases = [_Basis(degree, s.x_start, s.x_end) for s in model.segments]
        K = np.zeros((n, n))
        M = np.zeros((n, n))
        propeller_load = np.zeros(n)
        precone_load = np.zeros(n)
        nodes, weights = legendre.leggauss(degree + quadrature_extra)
        omega2 = speed_rad_per_s**2
        cb, sb = np.cos(model.precone_rad), np.sin(model.precone_rad)
        c_p = model.slope_product_factor
        for index, (segment, basis) in enumerate(zip(model.segments, self.bases)):
            x = segment.x_start + (nodes + 1.0) * basis.half_length
            w = weights * basis.half_length
            B0 = basis.values("v", x, 0)
            B1 = basis.values("v", x, 1)
            B2 = basis.values("v", x, 2)
            T0 = basis.values("phi", x, 0)
            T1 = basis.values("phi", x, 1)
            m = segment.mass_per_length(x)
            ei_f = segment.flap_stiffness(x)
            ei_c = segment.chord_stiffness(x)
            gj = segment.torsion_stiffness(x)
            i_f = segment.flap_section_inertia(x)
            i_c = segment.chord_section_inertia(x)
            alpha = segment.section_angle_rad(x)
            # precone: the axial force is the axial part of the centrifugal load
            tension = omega2 * cb**2 * segment.axial_force_per_speed2(x)
            c, s = np.cos(alpha), np.sin(alpha)
            # bending stiffness about hub y (flap curvature -w'') and z (lag curvature v'')
            d_yy = ei_f * c**2 + ei_c * s**2
            d_zz = ei_f * s**2 + ei_c * c**2
            d_yz = (ei_f - ei_c) * s * c
            # section second moments of mass in hub axes
            s_yy = i_c * c**2 + i_f * s**2
            s_zz = i_f * c**2 + i_c * s**2
            s_yz = (i_c - i_f) * s * c

            def gram(A, weight, B, w=w):
                return (A * (w * weight)[:, None]).T @ B

            # Section terms: the module docstring's expansion of
            # Omega^2 n.R S R^T n / 2, n = (sin b, 0, cos b) the shaft in coned axes.
            kvv = (gram(B2, d_zz, B2) + gram(B1, tension, B1) - omega2 * gram(B0, m, B0)
                   + omega2 * sb**2 * gram(B1, s_yy, B1))
            kww = (gram(B2, d_yy, B2) + gram(B1, tension, B1) - omega2 * sb**2 * gram(B0, m, B0)
                   - omega2 * (cb**2 - sb**2) * gram(B1, s_zz, B1))
            kvw = -gram(B2, d_yz, B2) + 0.5 * omega2 * (2.0 * sb**2 - c_p * cb**2) * gram(B1, s_yz, B1)
            kpp = gram(T1, gj, T1) + omega2 * cb**2 * gram(T0, (i_c - i_f) * np.cos(2.0 * alpha), T0)
            kpv = omega2 * sb * cb * gram(T0, 0.5 * s_zz - s_yy, B1)
            kpw = -1.5 * omega2 * sb * cb * gram(T0, s_yz, B1)
            mvv = gram(B0, m, B0) + gram(B1, s_yy, B1)
            mww = gram(B0, m, B0) + gram(B1, s_zz, B1)
            mvw = gram(B1, s_yz, B1)
            mpp = gram(T0, i_f + i_c, T0)
            o = index * self.n_per_segment
            v_, w_, p_ = (slice(o + k * n_field, o + (k + 1) * n_field) for k in range(3))
            K[v_, v_] += kvv
            K[w_, w_] += kww
            K[v_, w_] += kvw
            K[w_, v_] += kvw.T
            K[p_, p_] += kpp
            K[p_, v_] += kpv
            K[v_, p_] += kpv.T
            K[p_, w_] += kpw
            K[w_, p_] += kpw.T
            M[v_, v_] += mvv
            M[w_, w_] += mww
            M[v_, w_] += mvw
            M[w_, v_] += mvw.T
            M[p_, p_] += mpp
            # first-order term Omega^2 S_yz phi of the centrifugal potential (the
            # steady propeller moment), kept only for the static estimate
            propeller_load[p_] += omega2 * T0.T @ (w * s_yz)
            # first-order terms precone adds: the normal part of the centrifugal
            # force, the section moments, the propeller moment's change (cos^2 b - 1)
            precone_load[w_] += omega2 * sb * cb * (B0.T @ (w * m * x) - B1.T @ (w * s_zz))
            precone_load[v_] -= omega2 * sb * cb * B1.T @ (w * s_yz)
            precone_load[p_] -= omega2 * sb**2 * T0.T @ (w * s_yz)
        for spring in model.springs:
            row = self.functional(spring.terms)
            K += spring.stiffness * np.outer(row, row)
        for product in model.products:
            a, b = self.functional(product.a), self.functional(product.b)
            # per_speed2 products carry axial centrifugal forces: cos^2 b, as the tension
            coefficient = product.coefficient * (omega2 * cb**2 if product.per_speed2 else 1.0)
            K += coefficient * (np.outer(a, b) + np.outer(b, a))
        rows = [self.functional(terms) for terms in model.constraints]
        rows += self._continuity_rows()
        self.C = np.array(rows) if rows else np.zeros((0, n))
        self.K = 0.5 * (K + K.T)
        self.M = 0.5 * (M + M.T)
        self.propeller_load = propeller_load
        self.precone_load = precone_load

    def field_slice(self, segment_index: int, field_name: str) -> slice:
        n_field = self.degree + 1
        o = segment_index * self.n_per_segment + FIELDS.index(field_name) * n_field
        return slice(o, o + n_field)

    def segment_at(self, member: str, x: float) -> int:
        candidates = [
            i
            for i, s in enumerate(self.model.segments)
            if s.member == member and s.x_start - 1e-12 <= x <= s.x_end + 1e-12
        ]
        if not candidates:
            raise ValueError(f"no segment of member {member!r} contains x = {x}")
        return candidates[0]

    def functional(self, terms) -> np.ndarray:
        row = np.zeros(self.n_dof)
        for term in terms:
            index = self.segment_at(term.member, term.x)
            values = self.bases[index].values(term.field, term.x, term.derivative)[0]
            row[self.field_slice(index, term.field)] += term.coefficient * values
        return row

    def _continuity_rows(self):
        rows = []
        segments = self.model.segments
        for i, a in enumerate(segments):
            for j, b in enumerate(segments):
                if j <= i or a.member != b.member:
                    continue
                if abs(a.x_end - b.x_start) < 1e-12:
                    left, right, x = i, j, a.x_end
                elif abs(b.x_end - a.x_start) < 1e-12:
                    left, right, x = j, i, a.x_start
                else:
                    continue
                for field_name, orders in (("v", (0, 1)), ("w", (0, 1)), ("phi", (0,))):
                    for k in orders:
                        row = np.zeros(self.n_dof)
                        row[self.field_slice(left, field_name)] += self.bases[left].values(field_name, x, k)[0]
                        row[self.field_slice(right, field_name)] -= self.bases[right].values(field_name, x, k)[0]
                        rows.append(row)
        return rows




# --- eigen-solution ----------------------------------------------------------


class _Reduction:
    """Scaled null-space basis of the constraints: coefficients q = T y for free y."""

    def __init__(self, assembly: _Assembly):
        stiffness_diagonal = np.abs(np.diag(assembly.K))
        mass_diagonal = np.abs(np.diag(assembly.M))
        size = stiffness_diagonal / stiffness_diagonal.mean()
        if mass_diagonal.any():
            size = size + mass_diagonal / mass_diagonal.mean()
        # Equilibrate the basis (stiff and soft members differ by 1e5 in EI)
        # before taking the null space, so the reduced matrices stay well scaled.
        scale = 1.0 / np.sqrt(np.where(size > 0.0, size, 1.0))
        rows = assembly.C * scale[None, :]
        rows = rows / np.linalg.norm(rows, axis=1, keepdims=True)
        self.T = scale[:, None] * scipy.linalg.null_space(rows)
        self.K = self.T.T @ assembly.K @ self.T
        self.M = self.T.T @ assembly.M @ self.T


def _eigensolution(assembly: _Assembly, n_modes: int):
    """(omega^2 ascending, coefficient vectors mass-normalized) of the lowest n_modes finite modes."""
    reduction = _Reduction(assembly)
    # Solve M y = mu K y for the largest mu = 1 / omega^2: the Cholesky factor is
    # taken of K, and the low modes (largest mu) come out with full relative
    # precision, which the direct form K y = omega^2 M y loses to the 4e12
    # spread of the Ritz spectrum (measured: 3e-8 on the Table 4 first mode).
    n = reduction.K.shape[0]
    count = min(n_modes, n)
    try:
        mu, y = scipy.linalg.eigh(reduction.M, reduction.K, subset_by_index=[n - count, n - 1])
    except np.linalg.LinAlgError:
        # K not positive definite (a mode with omega^2 <= 0, e.g. a member
        # buckled by its centrifugal compression): fall back to the direct form.
        omega2, y = scipy.linalg.eigh(reduction.K, reduction.M, subset_by_index=[0, count - 1])
        mu = None
    if mu is not None:
        mu, y = mu[::-1], y[:, ::-1]
        finite = mu > 0.0
        omega2, y = 1.0 / mu[finite], y[:, finite]
    q = reduction.T @ y
    q = q / np.sqrt(np.einsum("im,ij,jm->m", q, assembly.M, q))
    return omega2, q


def _static_deflection(assembly: _Assembly, load: np.ndarray) -> np.ndarray:
    """Coefficients q of K q = -load under the constraints."""
    reduction = _Reduction(assembly)
    y = np.linalg.solve(reduction.K, -reduction.T.T @ load)
    return reduction.T @ y


# --- results -----------------------------------------------------------------


class ModeShapes:
    """Mass-normalized mode shapes (q^T M q = 1) evaluated anywhere on the members."""

    def __init__(self, assembly: _Assembly, coefficients: np.ndarray):
        self._assembly = assembly
        self._coefficients = coefficients

    @property
    def members(self) -> tuple[str, ...]:
        return tuple(dict.fromkeys(s.member for s in self._assembly.model.segments))

    def evaluate(self, member: str, x, field_name: str, derivative: int = 0) -> np.ndarray:
        """(len(x), n modes) array of a field (v, w or phi) or its x-derivative on a member."""
        x = np.atleast_1d(np.asarray(x, dtype=float))
        out = np.full((x.size, self._coefficients.shape[1]), np.nan)
        pending = np.ones(x.size, dtype=bool)
        for index, segment in enumerate(self._assembly.model.segments):
            if segment.member != member:
                continue
            inside = pending & (x >= segment.x_start - 1e-12) & (x <= segment.x_end + 1e-12)
            if inside.any():
                values = self._assembly.bases[index].values(field_name, x[inside], derivative)
                out[inside] = values @ self._coefficients[self._assembly.field_slice(index, field_name)]
                pending &= ~inside
        if pending.any():
            raise ValueError(f"member {member!r} does not reach x = {x[pending]}")
        return out


class BladeModes(NamedTuple):
    """Rotating-frame natural modes, lowest first.

    frequencies_hz: natural frequencies (Hz; cycles per second of the units used).
    labels: "flap 1", "lag 1", "torsion 1", "flap 2", ... numbered within each family.
    families: "flap", "lag" or "torsion", the largest kinetic-energy share.
    kinetic_energy_shares: (n modes, 3) shares of flap, lag, torsion (sum 1).
    shapes: ModeShapes (v lag +y, w flap +z, phi nose-up twist; per member).
    """

    frequencies_hz: np.ndarray
    labels: tuple[str, ...]
    families: tuple[str, ...]
    kinetic_energy_shares: np.ndarray
    shapes: ModeShapes


def _kinetic_energy_shares(assembly: _Assembly, q: np.ndarray) -> np.ndarray:
    """Flap, lag and torsion parts of q^T M q; the v-w rotary-inertia cross term split evenly."""
    shares = np.zeros((q.shape[1], 3))
    M = assembly.M
    for index in range(len(assembly.model.segments)):
        v_ = assembly.field_slice(index, "v")
        w_ = assembly.field_slice(index, "w")
        p_ = assembly.field_slice(index, "phi")
        qv, qw, qp = q[v_], q[w_], q[p_]
        cross = np.einsum("im,ij,jm->m", qv, M[v_, w_], qw)
        shares[:, 0] += np.einsum("im,ij,jm->m", qw, M[w_, w_], qw) + cross
        shares[:, 1] += np.einsum("im,ij,jm->m", qv, M[v_, v_], qv) + cross
        shares[:, 2] += np.einsum("im,ij,jm->m", qp, M[p_, p_], qp)
    return shares / shares.sum(axis=1, keepdims=True)


def solve_modes(model: RitzModel, speed_rad_per_s: float, degree: int, n_modes: int) -> BladeModes:
    """The lowest n_modes rotating-frame modes of a RitzModel with polynomials of the given degree."""
    assembly = _Assembly(model, speed_rad_per_s, degree)
    omega2, q = _eigensolution(assembly, n_modes)
    shares = _kinetic_energy_shares(assembly, q)
    families = tuple(FAMILIES[k] for k in np.argmax(shares, axis=1))
    counts = dict.fromkeys(FAMILIES, 0)
    labels = []
    for family in families:
        counts[family] += 1
        labels.append(f"{family} {counts[family]}")
    # Sign: the dominant field's largest value over the members is positive.
    field_of = {"flap": "w", "lag": "v", "torsion": "phi"}
    shapes = ModeShapes(assembly, q)
    for k, family in enumerate(families):
        samples = np.concatenate(
            [
                shapes.evaluate(s.member, np.linspace(s.x_start, s.x_end, 9), field_of[family])[:, k]
                for s in model.segments
            ]
        )
        if samples[np.argmax(np.abs(samples))] < 0.0:
            q[:, k] = -q[:, k]
    frequencies_hz = np.sign(omega2) * np.sqrt(np.abs(omega2)) / (2.0 * np.pi)
    return BladeModes(frequencies_hz, tuple(labels), families, shares, ModeShapes(assembly, q))


# --- general rotating cantilever --------------------------------------------


@dataclass(frozen=True)
class RotatingCantilever:
    """A uniform, linearly twisted cantilever clamped at root_radius, free at tip_radius (consistent units).

    Section angle alpha(x) = root_pitch_rad + twist_rate_rad_per_length (x - root_radius).
    """

    tip_radius: float
    mass_per_length: float
    flap_stiffness: float
    chord_stiffness: float
    torsion_stiffness: float
    flap_section_inertia: float = 0.0
    chord_section_inertia: float = 0.0
    root_radius: float = 0.0
    root_pitch_rad: float = 0.0
    twist_rate_rad_per_length: float = 0.0


def cantilever_model(beam: RotatingCantilever, n_segments: int = 1, slope_product_factor: float = 1.0) -> RitzModel:
    """The RitzModel of a RotatingCantilever, split into n_segments equal pieces."""
    m = beam.mass_per_length
    e, R = beam.root_radius, beam.tip_radius
    edges = np.linspace(e, R, n_segments + 1)
    segments = tuple(
        Segment(
            member="beam",
            x_start=float(a),
            x_end=float(b),
            mass_per_length=constant(m),
            flap_stiffness=constant(beam.flap_stiffness),
            chord_stiffness=constant(beam.chord_stiffness),
            torsion_stiffness=constant(beam.torsion_stiffness),
            flap_section_inertia=constant(beam.flap_section_inertia),
            chord_section_inertia=constant(beam.chord_section_inertia),
            section_angle_rad=linear(
                e, beam.root_pitch_rad, R, beam.root_pitch_rad + beam.twist_rate_rad_per_length * (R - e)
            ),
            # T(x) / Omega^2 = int_x^R m xi dxi
            axial_force_per_speed2=lambda x: 0.5 * m * (R**2 - np.asarray(x, dtype=float) ** 2),
        )
        for a, b in zip(edges[:-1], edges[1:])
    )
    clamp = tuple((PointTerm(1.0, "beam", e, f, k),) for f, k in (("v", 0), ("v", 1), ("w", 0), ("w", 1), ("phi", 0)))
    return RitzModel(segments, constraints=clamp, slope_product_factor=slope_product_factor)


def rotating_cantilever_modes(
    beam: RotatingCantilever, rotor_speed_rad_per_s: float, n_modes: int = 12, degree: int = 24, n_segments: int = 1
) -> BladeModes:
    """Rotating-frame modes of a RotatingCantilever at rotor speed Omega (rad per time unit)."""
    return solve_modes(cantilever_model(beam, n_segments), rotor_speed_rad_per_s, degree, n_modes)


def rotating_cantilever_static_coning(
    beam: RotatingCantilever, rotor_speed_rad_per_s: float, precone_rad: float, degree: int = 24, n_segments: int = 1
) -> ModeShapes:
    """Static deflection of a RotatingCantilever coned at the hub centre, under the loads precone creates.

    As table4_static_coning (module docstring, "Precone"); fields in the
    coned frame, member "beam", one column.
    """
    model = replace(cantilever_model(beam, n_segments), precone_rad=precone_rad)
    assembly = _Assembly(model, rotor_speed_rad_per_s, degree)
    return ModeShapes(assembly, _static_deflection(assembly, assembly.precone_load)[:, None])


# --- the paper's Table 4 blade (dual load path) -------------------------------

GRAVITY_IN_PER_S2 = 386.0886
"""Standard gravity (docs/design.md shared constants): Table 1 gives weights, mass = weight / g."""


@dataclass(frozen=True)
class Table4Blade:
    """The elastic blade of the paper's Table 4 on the dual load path of Table 2 (inch, lb, s).

    Any field can be overridden (table4_blade_frequencies(**overrides));
    the *_scale fields multiply the Table 4 values.
    """

    radius_in: float = 48.0  # Table 1
    inner_bearing_station_in: float = 2.5  # Table 2 (also the pitch horn's cuff node)
    outer_bearing_station_in: float = 7.5  # Table 2 (yoke tip, cuff/blade joint)
    yoke_flap_stiffness_root_lb_in2: float = 36000.0  # Table 4, at 0 in
    yoke_flap_stiffness_tip_lb_in2: float = 5040.0  # Table 4, at 7.5 in
    yoke_chord_stiffness_root_lb_in2: float = 288000.0  # Table 4
    yoke_chord_stiffness_tip_lb_in2: float = 100800.0  # Table 4
    yoke_torsion_stiffness_lb_in2: float = 1.008e7  # Table 4
    cuff_flap_stiffness_lb_in2: float = 1.728e6  # Table 4
    cuff_chord_stiffness_lb_in2: float = 1.728e6  # Table 4
    cuff_torsion_stiffness_lb_in2: float = 1.008e9  # Table 4
    blade_flap_stiffness_lb_in2: float = 1.44e7  # Table 4
    blade_chord_stiffness_lb_in2: float = 1.44e7  # Table 4
    blade_torsion_stiffness_lb_in2: float = 1.008e9  # Table 4
    weight_per_length_lb_per_in: float = 0.06  # Table 1, hub centre to tip
    flap_section_inertia_lb_s2: float = 1.1e-5  # Table 4, per inch, about the chord line
    chord_section_inertia_lb_s2: float = 2.0e-4  # Table 4, per inch, about the thickness axis
    bearing_lateral_stiffness_lb_per_in: float = 90000.0  # Table 2, k_y = k_z, both bearings
    bearing_rotational_stiffness_in_lb_per_rad: float = 57.296  # Table 2, each rotation, both bearings
    pitch_link_stiffness_lb_per_in: float = 558.33  # Table 4
    horn_radius_in: float = float(np.hypot(0.7, 2.6))  # paper text: horn point 0.7 in span, 2.6 in chord
    pitch_link_length_in: float = 12.0  # paper text: swashplate end 12 in below the hub plane
    twist_at_three_quarter_radius_deg: float = 15.0  # Table 1
    twist_rate_deg_per_radius: float = -40.0  # Table 1, linear
    yoke_flap_stiffness_scale: float = 1.0
    yoke_chord_stiffness_scale: float = 1.0
    beam_stiffness_scale: float = 1.0  # every EI and GJ of yoke, cuff and blade

    @property
    def mass_per_length_lb_s2_per_in2(self) -> float:
        return self.weight_per_length_lb_per_in / GRAVITY_IN_PER_S2

    def blade_twist_rad(self, x_in):
        """Built-in twist of the blade sections (Table 1: 15 deg at 0.75 R, -40 deg per radius, linear)."""
        x = np.asarray(x_in, dtype=float)
        deg = self.twist_at_three_quarter_radius_deg + self.twist_rate_deg_per_radius * (x / self.radius_in - 0.75)
        return np.radians(deg)


@dataclass(frozen=True)
class PitchLinkGeometry:
    """The pitch horn and link at collective theta_c, in the blade's axes (x span, y leading edge, z upstream).

    The blade's axes are the hub's coned by the precone beta (x along the
    coned pitch axis, z its flap direction); without precone, the hub's.
    horn_arm_in: from the cuff node at the inner bearing to the horn point,
    rotated with the collective; link_direction: unit vector from the
    swashplate end to the horn point; swashplate_z_in: the swashplate end's
    position along the shaft (hub frame) that leaves the link unstrained at
    theta_c.
    """

    horn_point_in: np.ndarray
    horn_arm_in: np.ndarray
    link_direction: np.ndarray
    swashplate_z_in: float

    def stretch_terms(self, station_in: float) -> tuple[PointTerm, ...]:
        """First-order link stretch: link_direction . (u_cuff + theta x horn_arm), theta = (phi, -w', v').

        The cuff's axial displacement is second order (foreshortening) and the
        link is unstrained at the reference, so of the axial part only
        e_x (theta x arm)_x enters; e_x is nonzero under precone (the link,
        parallel to the shaft, is tilted from the coned flap direction).
        """
        ex, ey, ez = self.link_direction
        ax, ay, az = self.horn_arm_in
        return (
            PointTerm(ey, "cuff_blade", station_in, "v"),
            PointTerm(ey * ax - ex * ay, "cuff_blade", station_in, "v", 1),
            PointTerm(ez, "cuff_blade", station_in, "w"),
            PointTerm(ez * ax - ex * az, "cuff_blade", station_in, "w", 1),
            PointTerm(ez * ay - ey * az, "cuff_blade", station_in, "phi"),
        )


def coned_axes(precone_rad: float) -> np.ndarray:
    """Columns: the coned span, lead and flap directions in hub axes (precone beta about the hub's -y)."""
    cb, sb = np.cos(precone_rad), np.sin(precone_rad)
    return np.array([[cb, 0.0, -sb], [0.0, 1.0, 0.0], [sb, 0.0, cb]])


def pitch_link_geometry(
    blade: Table4Blade,
    collective_rad: float,
    delta3_rad: float,
    horn_pitch_rad: float | None = None,
    precone_rad: float = 0.0,
) -> PitchLinkGeometry:
    """Horn point and link direction at collective theta_c (the design document's link and precone conventions).

    horn_pitch_rad (default theta_c) turns the horn further with the cuff
    while the swashplate end stays where theta_c put it (used only to
    estimate the effect of the static pitch deflection). precone_rad cones
    the pitch axis and the horn with the blade; the swashplate end stays
    below the zero-collective horn point along the shaft.
    """
    r = blade.horn_radius_in
    # At zero collective: horn point on the circle about the shaft through the
    # paper's point (0.7, -2.6), at delta3 = -atan(x_h / |y_h|); trailing edge side.
    x_h, y_h = r * np.sin(-delta3_rad), -r * np.cos(delta3_rad)
    def turned(angle):  # the horn point turned with the blade about its pitch axis (x)
        return np.array([x_h, y_h * np.cos(angle), y_h * np.sin(angle)])

    # Swashplate end (hub frame) below the zero-collective horn point, moved
    # only along the shaft, so that the link keeps its length (unstrained) at
    # theta_c with no deflection.
    axes = coned_axes(precone_rad)
    commanded, below = axes @ turned(collective_rad), axes @ turned(0.0)
    offset = np.hypot(commanded[0] - below[0], commanded[1] - below[1])
    z_s = commanded[2] - np.sqrt(blade.pitch_link_length_in**2 - offset**2)
    horn = turned(collective_rad if horn_pitch_rad is None else horn_pitch_rad)
    arm = horn - np.array([blade.inner_bearing_station_in, 0.0, 0.0])
    link = axes.T @ (axes @ horn - np.array([below[0], below[1], z_s]))
    return PitchLinkGeometry(horn, arm, link / np.linalg.norm(link), float(z_s))


OUTER_BEARING_AXES = ("hub", "yoke", "cuff")


def table4_model(
    blade: Table4Blade,
    collective_rad: float = 0.0,
    delta3_rad: float = np.radians(-15.0),
    pitch_offset_rad: Callable[[str, np.ndarray], np.ndarray] | None = None,
    slope_product_factor: float = 1.0,
    products: tuple[Product, ...] = (),
    horn_pitch_rad: float | None = None,
    outer_bearing_axis: str = "hub",
    precone_rad: float = 0.0,
) -> RitzModel:
    """The RitzModel of the Table 4 blade: yoke 0-7.5 in clamped at 0, cuff/blade 2.5-48 in, bearings, link.

    pitch_offset_rad(member, x) adds to the section angles, horn_pitch_rad
    turns the horn away from theta_c, products adds second-order load terms:
    all three only to estimate what linearizing about the straight state
    leaves out (static_preload_estimate). outer_bearing_axis: the direction
    along which the outer bearing is axially rigid, "hub" (hub x), "yoke"
    (turning with the yoke tip) or "cuff" (turning with the cuff/blade); see
    the module docstring. precone_rad: the whole blade coned at the hub
    centre (module docstring, "Precone"); "hub" is then the coned span axis.
    """
    if outer_bearing_axis not in OUTER_BEARING_AXES:
        raise ValueError(f"outer_bearing_axis must be one of {OUTER_BEARING_AXES}, got {outer_bearing_axis!r}")
    m = blade.mass_per_length_lb_s2_per_in2
    x_i, x_o, R = blade.inner_bearing_station_in, blade.outer_bearing_station_in, blade.radius_in
    i_f, i_c = blade.flap_section_inertia_lb_s2, blade.chord_section_inertia_lb_s2
    k = blade.beam_stiffness_scale
    yoke_flap = linear(0.0, blade.yoke_flap_stiffness_root_lb_in2, x_o, blade.yoke_flap_stiffness_tip_lb_in2)
    yoke_chord = linear(0.0, blade.yoke_chord_stiffness_root_lb_in2, x_o, blade.yoke_chord_stiffness_tip_lb_in2)
    yoke_flap_scale = k * blade.yoke_flap_stiffness_scale
    yoke_chord_scale = k * blade.yoke_chord_stiffness_scale

    def offset(member):
        if pitch_offset_rad is None:
            return lambda x: 0.0
        return lambda x: pitch_offset_rad(member, x)

    def angle(member, base):
        extra = offset(member)
        return lambda x: base(x) + extra(x)

    # Axial forces / Omega^2 (docs/design.md dual load path): the cuff is axially
    # free at the inner bearing, so it is compressed by its own centrifugal
    # force; the outer bearing passes cuff + blade centrifugal force into the
    # yoke tip; inboard of 2.5 in the yoke carries everything outboard.
    outer_bearing_force = 0.25 * m * (x_o**2 - x_i**2) + 0.5 * m * (R**2 - x_o**2)

    def yoke_inner_force(x):
        return 0.5 * m * (R**2 - np.asarray(x, dtype=float) ** 2)

    def yoke_outer_force(x):
        return 0.25 * m * (x_o**2 - np.asarray(x, dtype=float) ** 2) + outer_bearing_force

    def cuff_force(x):
        return -0.25 * m * (np.asarray(x, dtype=float) ** 2 - x_i**2)

    def blade_force(x):
        return 0.5 * m * (R**2 - np.asarray(x, dtype=float) ** 2)

    def scaled(profile, factor):
        return lambda x: factor * profile(x)

    yoke_common = dict(
        member="yoke",
        flap_stiffness=scaled(yoke_flap, yoke_flap_scale),
        chord_stiffness=scaled(yoke_chord, yoke_chord_scale),
        torsion_stiffness=constant(k * blade.yoke_torsion_stiffness_lb_in2),
        section_angle_rad=angle("yoke", constant(0.0)),  # the yoke does not feather
    )
    segments = (
        Segment(
            x_start=0.0,
            x_end=x_i,
            mass_per_length=constant(m),
            flap_section_inertia=constant(i_f),
            chord_section_inertia=constant(i_c),
            axial_force_per_speed2=yoke_inner_force,
            **yoke_common,
        ),
        Segment(
            x_start=x_i,
            x_end=x_o,
            mass_per_length=constant(0.5 * m),
            flap_section_inertia=constant(0.5 * i_f),
            chord_section_inertia=constant(0.5 * i_c),
            axial_force_per_speed2=yoke_outer_force,
            **yoke_common,
        ),
        Segment(
            member="cuff_blade",
            x_start=x_i,
            x_end=x_o,
            mass_per_length=constant(0.5 * m),
            flap_stiffness=constant(k * blade.cuff_flap_stiffness_lb_in2),
            chord_stiffness=constant(k * blade.cuff_chord_stiffness_lb_in2),
            torsion_stiffness=constant(k * blade.cuff_torsion_stiffness_lb_in2),
            flap_section_inertia=constant(0.5 * i_f),
            chord_section_inertia=constant(0.5 * i_c),
            section_angle_rad=angle("cuff_blade", constant(collective_rad)),  # untwisted cuff
            axial_force_per_speed2=cuff_force,
        ),
        Segment(
            member="cuff_blade",
            x_start=x_o,
            x_end=R,
            mass_per_length=constant(m),
            flap_stiffness=constant(k * blade.blade_flap_stiffness_lb_in2),
            chord_stiffness=constant(k * blade.blade_chord_stiffness_lb_in2),
            torsion_stiffness=constant(k * blade.blade_torsion_stiffness_lb_in2),
            flap_section_inertia=constant(i_f),
            chord_section_inertia=constant(i_c),
            section_angle_rad=angle("cuff_blade", lambda x: collective_rad + blade.blade_twist_rad(x)),
            axial_force_per_speed2=blade_force,
        ),
    )
    springs = []
    for station in (x_i, x_o):
        for field_name, derivative, stiffness in (
            ("v", 0, blade.bearing_lateral_stiffness_lb_per_in),
            ("w", 0, blade.bearing_lateral_stiffness_lb_per_in),
            ("phi", 0, blade.bearing_rotational_stiffness_in_lb_per_rad),
            ("w", 1, blade.bearing_rotational_stiffness_in_lb_per_rad),
            ("v", 1, blade.bearing_rotational_stiffness_in_lb_per_rad),
        ):
            springs.append(
                Spring(
                    stiffness,
                    (
                        PointTerm(1.0, "cuff_blade", station, field_name, derivative),
                        PointTerm(-1.0, "yoke", station, field_name, derivative),
                    ),
                )
            )
    link = pitch_link_geometry(blade, collective_rad, delta3_rad, horn_pitch_rad, precone_rad)
    springs.append(Spring(blade.pitch_link_stiffness_lb_per_in, link.stretch_terms(x_i)))
    if outer_bearing_axis != "hub":
        # Axial constraint along e = e_x + theta x e_x of the chosen body: the
        # cuff/blade moves axially by -(v' dv + w' dw) (slopes of that body,
        # dv, dw the bearing's relative displacements), and its centrifugal
        # force F does the work F (v' dv + w' dw).
        member = "yoke" if outer_bearing_axis == "yoke" else "cuff_blade"
        products = tuple(products) + tuple(
            Product(
                outer_bearing_force,
                (PointTerm(1.0, "cuff_blade", x_o, f), PointTerm(-1.0, "yoke", x_o, f)),
                (PointTerm(1.0, member, x_o, f, 1),),
                per_speed2=True,
            )
            for f in ("v", "w")
        )
    clamp = tuple((PointTerm(1.0, "yoke", 0.0, f, d),) for f, d in (("v", 0), ("v", 1), ("w", 0), ("w", 1), ("phi", 0)))
    return RitzModel(segments, tuple(springs), tuple(products), clamp, slope_product_factor, precone_rad)


DEFAULT_DEGREE = 20


def table4_blade_frequencies(
    rotor_speed_rpm: float,
    collective_deg: float = 0.0,
    delta3_deg: float = -15.0,
    n_modes: int = 10,
    degree: int = DEFAULT_DEGREE,
    outer_bearing_axis: str = "hub",
    about_static_pitch: bool = False,
    **property_overrides,
) -> BladeModes:
    """Rotating-frame modes of the Table 4 blade, hub clamped, swashplate held, Coriolis out.

    rotor_speed_rpm: Omega; collective_deg: theta_c, the commanded root pitch
    (the link unstrained at theta_c with no deflection); delta3_deg: the
    nominal delta3 at zero collective; property_overrides: Table4Blade
    fields (unknown names raise TypeError). outer_bearing_axis: see
    table4_model. about_static_pitch: re-linearize with the section angles
    and the horn turned by the static pitch deflection under the dropped
    first-order loads (the main part of linearizing about the static
    equilibrium; see the module docstring); default: the straight state.
    """
    blade = replace(Table4Blade(), **property_overrides)
    theta_c, delta3 = np.radians(collective_deg), np.radians(delta3_deg)
    speed = rotor_speed_rpm * np.pi / 30.0
    extra = {}
    if about_static_pitch:
        static = _static_pitch(blade, theta_c, delta3, speed, degree)
        extra = dict(pitch_offset_rad=static.pitch_offset_rad, horn_pitch_rad=theta_c + static.horn_pitch_rad)
    model = table4_model(blade, theta_c, delta3, outer_bearing_axis=outer_bearing_axis, **extra)
    return solve_modes(model, speed, degree, n_modes)


# --- what linearizing about the straight state leaves out ----------------------


@dataclass(frozen=True)
class PreloadEstimate:
    """Size of the effects of the steady loads the oracle drops (see the module docstring).

    Relative frequency shifts are per mode of `frequencies_hz` (the oracle's
    own modes, same order); each effect is estimated on its own.
    """

    frequencies_hz: np.ndarray
    labels: tuple[str, ...]
    static_pitch_at_horn_rad: float  # cuff pitch deflection at the horn station (nose up)
    static_twist_at_tip_rad: float  # tip pitch deflection relative to the horn station
    static_link_force_lb: float  # tension positive
    shift_static_pitch: np.ndarray  # re-linearized at the statically deflected section angles and horn
    shift_rotation_parametrization: np.ndarray  # slope-product factor 0 or 2 instead of 1 (larger shift)
    shift_bearing_preload: np.ndarray  # +-(M_0 / 2)(a x b)_x at both bearings (larger shift)
    shift_outer_bearing_axis: np.ndarray  # axial constraint along the yoke-tip or cuff axis (larger shift)


@dataclass(frozen=True)
class _StaticPitch:
    pitch_offset_rad: Callable[[str, np.ndarray], np.ndarray]
    horn_pitch_rad: float
    tip_twist_rad: float
    link_force_lb: float


def _unconed_load(assembly: _Assembly, blade: Table4Blade, theta_c: float) -> np.ndarray:
    """The first-order loads of the Table 4 blade without precone (gradient of the energy, K q = -load).

    The twisted sections' propeller moment Omega^2 S_yz, and the bearing
    rotational springs preloaded by theta_c (their relative pitch at the
    reference is theta_c; they are unstrained at zero collective). The link
    is unstrained at theta_c by construction.
    """
    load = assembly.propeller_load.copy()
    k_theta = blade.bearing_rotational_stiffness_in_lb_per_rad
    for station in (blade.inner_bearing_station_in, blade.outer_bearing_station_in):
        relative_pitch = (PointTerm(1.0, "cuff_blade", station, "phi"), PointTerm(-1.0, "yoke", station, "phi"))
        load += k_theta * theta_c * assembly.functional(relative_pitch)
    return load


def _static_pitch(blade: Table4Blade, theta_c: float, delta3: float, speed: float, degree: int) -> _StaticPitch:
    """Linear static response at the straight state to the first-order loads the eigen-analysis drops."""
    assembly = _Assembly(table4_model(blade, theta_c, delta3), speed, degree)
    load = _unconed_load(assembly, blade, theta_c)
    deflection = ModeShapes(assembly, _static_deflection(assembly, load)[:, None])

    def pitch_offset(member, x):
        return deflection.evaluate(member, x, "phi")[:, 0]

    x_i = blade.inner_bearing_station_in
    horn_pitch = float(pitch_offset("cuff_blade", x_i)[0])
    tip_twist = float(pitch_offset("cuff_blade", blade.radius_in)[0]) - horn_pitch
    link = pitch_link_geometry(blade, theta_c, delta3)
    stretch = sum(
        t.coefficient * deflection.evaluate(t.member, t.x, t.field, t.derivative)[0, 0] for t in link.stretch_terms(x_i)
    )
    return _StaticPitch(pitch_offset, horn_pitch, tip_twist, float(blade.pitch_link_stiffness_lb_per_in * stretch))


def static_preload_estimate(
    rotor_speed_rpm: float,
    collective_deg: float = 0.0,
    delta3_deg: float = -15.0,
    n_modes: int = 6,
    degree: int = DEFAULT_DEGREE,
    **property_overrides,
) -> PreloadEstimate:
    """How much the steady propeller moment and bearing preload, dropped by the oracle, would move its frequencies."""
    blade = replace(Table4Blade(), **property_overrides)
    theta_c, delta3 = np.radians(collective_deg), np.radians(delta3_deg)
    speed = rotor_speed_rpm * np.pi / 30.0
    x_i, x_o = blade.inner_bearing_station_in, blade.outer_bearing_station_in
    base_model = table4_model(blade, theta_c, delta3)
    base = solve_modes(base_model, speed, degree, n_modes)

    def shift(model):
        other = solve_modes(model, speed, degree, n_modes)
        return other.frequencies_hz / base.frequencies_hz - 1.0

    def larger(*shifts):
        stacked = np.vstack(shifts)
        return stacked[np.argmax(np.abs(stacked), axis=0), np.arange(stacked.shape[1])]

    static = _static_pitch(blade, theta_c, delta3, speed, degree)
    shift_static = shift(
        table4_model(
            blade, theta_c, delta3, pitch_offset_rad=static.pitch_offset_rad,
            horn_pitch_rad=theta_c + static.horn_pitch_rad,
        )
    )
    shift_parametrization = larger(
        *(shift(table4_model(blade, theta_c, delta3, slope_product_factor=c)) for c in (0.0, 2.0))
    )

    def slope(member, station, field_name):
        return (PointTerm(1.0, member, station, field_name, 1),)

    # The preloaded rotational springs (moment M_0 = k_theta theta_c about x):
    # the x part of the relative rotation vector of cuff (b) on yoke (a) has
    # the second-order term -(a x b)_x / 2; its sign and the finite-theta_c
    # conjugations depend on how the spring measures rotation, so +- is tried.
    preload_moment = blade.bearing_rotational_stiffness_in_lb_per_rad * theta_c
    bearing_products = []
    for station in (x_i, x_o):
        yoke_v, yoke_w = slope("yoke", station, "v"), slope("yoke", station, "w")
        cuff_v, cuff_w = slope("cuff_blade", station, "v"), slope("cuff_blade", station, "w")
        # (a x b)_x = v_y' w_c' - w_y' v_c' with a = (phi, -w', v') of the yoke, b of the cuff
        half = 0.5 * preload_moment
        bearing_products += [Product(half, yoke_v, cuff_w), Product(-half, yoke_w, cuff_v)]
    shift_preload = larger(
        *(
            shift(table4_model(blade, theta_c, delta3, products=tuple(
                replace(p, coefficient=sign * p.coefficient) for p in bearing_products
            )))
            for sign in (1.0, -1.0)
        )
    )
    shift_axis = larger(*(shift(table4_model(blade, theta_c, delta3, outer_bearing_axis=a)) for a in ("yoke", "cuff")))
    return PreloadEstimate(
        frequencies_hz=base.frequencies_hz,
        labels=base.labels,
        static_pitch_at_horn_rad=static.horn_pitch_rad,
        static_twist_at_tip_rad=static.tip_twist_rad,
        static_link_force_lb=static.link_force_lb,
        shift_static_pitch=shift_static,
        shift_rotation_parametrization=shift_parametrization,
        shift_bearing_preload=shift_preload,
        shift_outer_bearing_axis=shift_axis,
    )


# --- static coning under precone ---------------------------------------------


class StaticConing(NamedTuple):
    """Static in-vacuo deflection of the preconed Table 4 blade under the centrifugal field (linear theory).

    Coned-frame fields (module docstring, "Precone"): x along the coned pitch
    axis, w normal to it (upstream), v toward the leading edge, phi nose up.
    tip_flap_in: w(R). tip_flap_slope_rad: w'(R). tip_coning_deg: hub-frame
    angle of the tip tangent above the plane of rotation, precone + atan w'(R).
    tip_z_in: the tip's displacement along the shaft (upstream) from the
    undeformed coned tip, w(R) cos beta (the foreshortening's part, of
    order beta slope^2 R, is dropped). tip_height_in: the tip's height above
    the hub plane, R sin beta + tip_z_in. tip_lag_v_in: v(R) (the design
    document's named lag coordinate, positive opposite to rotation, is -v).
    horn_pitch_deg: phi at the horn's cuff node (2.5 in) relative to the hub.
    tip_twist_deg: phi(R) - phi(2.5 in), built-in twist excluded. link_force_lb:
    tension positive. deflection: ModeShapes with one column, the static
    deflection (evaluate(member, x, field, derivative)[:, 0]).
    """

    precone_deg: float
    tip_flap_in: float
    tip_flap_slope_rad: float
    tip_coning_deg: float
    tip_z_in: float
    tip_height_in: float
    tip_lag_v_in: float
    horn_pitch_deg: float
    tip_twist_deg: float
    link_force_lb: float
    deflection: ModeShapes


def table4_static_coning(
    rotor_speed_rpm: float,
    precone_deg: float,
    collective_deg: float = 0.0,
    delta3_deg: float = -15.0,
    degree: int = DEFAULT_DEGREE,
    outer_bearing_axis: str = "hub",
    unconed_loads: bool = False,
    **property_overrides,
) -> StaticConing:
    """The static flattening of the preconed Table 4 blade: hub and swashplate held, no air loads, no gravity.

    Solves K(beta) d = -f(beta) on the coned assembly (module docstring,
    "Precone"): K the full stiffness at the coned, undeformed reference
    (centrifugal terms, bearings, the link tilted from the coned flap
    direction), f the first-order loads precone creates, so that the
    deflection vanishes without precone. unconed_loads adds the first-order
    loads present without precone (propeller moment, bearing pitch springs
    preloaded by the collective; static_preload_estimate's), giving the whole
    linear static state. rotor_speed_rpm = 0 is the nonrotating limit: no
    load, the coning is the precone exactly. Other arguments as in
    table4_blade_frequencies.
    """
    blade = replace(Table4Blade(), **property_overrides)
    theta_c, delta3, beta = np.radians(collective_deg), np.radians(delta3_deg), np.radians(precone_deg)
    speed = rotor_speed_rpm * np.pi / 30.0
    model = table4_model(blade, theta_c, delta3, outer_bearing_axis=outer_bearing_axis, precone_rad=beta)
    assembly = _Assembly(model, speed, degree)
    load = assembly.precone_load
    if unconed_loads:
        load = load + _unconed_load(assembly, blade, theta_c)
    coefficients = _static_deflection(assembly, load)
    deflection = ModeShapes(assembly, coefficients[:, None])
    x_h, R = blade.inner_bearing_station_in, blade.radius_in

    def at(x, field_name, derivative=0):
        return float(deflection.evaluate("cuff_blade", x, field_name, derivative)[0, 0])

    link = pitch_link_geometry(blade, theta_c, delta3, precone_rad=beta)
    stretch = assembly.functional(link.stretch_terms(x_h)) @ coefficients
    tip_z = float(at(R, "w") * np.cos(beta))
    return StaticConing(
        precone_deg=float(precone_deg),
        tip_flap_in=at(R, "w"),
        tip_flap_slope_rad=at(R, "w", 1),
        tip_coning_deg=float(precone_deg + np.degrees(np.arctan(at(R, "w", 1)))),
        tip_z_in=tip_z,
        tip_height_in=float(R * np.sin(beta) + tip_z),
        tip_lag_v_in=at(R, "v"),
        horn_pitch_deg=float(np.degrees(at(x_h, "phi"))),
        tip_twist_deg=float(np.degrees(at(R, "phi") - at(x_h, "phi"))),
        link_force_lb=float(blade.pitch_link_stiffness_lb_per_in * stretch),
        deflection=deflection,
    )
