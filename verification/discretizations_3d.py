"""The discretizations the 3d explicit studies compare (verification/explicit_speed_3d,
verification/taylor_bar_3d): name -> the scene settings that select it."""

METHODS = {
    "fe": ["Discretization/Method=fe"],
    "fe one point": ["Discretization/Method=fe", "Discretization/Quadrature points=1"],
    "crk gauss 27": ["Discretization/Method=crk"],
    "crk vci 8": ["Discretization/Method=crk", "Discretization/Quadrature points=2",
                  "Discretization/CRK/Integration=vci"],
    # One point a cell: VCI passes the patch test; hourglass control on the particles at the
    # cell's vertices resists the patterns the centre point cannot see.
    "crk vci 1": ["Discretization/Method=crk", "Discretization/Quadrature points=1",
                  "Discretization/CRK/Integration=vci"],
    # One point a particle: stabilized conforming nodal integration (doc/mechanics.md).
    "crk scni": ["Discretization/Method=crk", "Discretization/CRK/Integration=scni"],
    # ... with one Gauss point on each half face of a nodal domain instead of 2 (a quarter of the
    # boundary points in 3d; the 2d copper bar's final length moves by 1.3e-3).
    "crk scni 1": ["Discretization/Method=crk", "Discretization/CRK/Integration=scni",
                   "Discretization/CRK/Nodal domain points=1"],
}
