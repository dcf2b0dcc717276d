"""A user's own law for the fit and sweep tests (defined outside the package)."""

from jaxterra.laws import PressureSinkageLaw, bekker, law


@law
class Stiffening(PressureSinkageLaw):
    """A user's own law: Bekker's pressure stiffened with depth, p = k z^n (1 + m z / b)."""

    m: object = 0.0  # [-]

    def __call__(self, soil, width, sinkage, slip=0.0):
        return bekker(sinkage, width, soil.k_c, soil.k_phi, soil.n) * (
            1.0 + self.m * sinkage / width)
