"""dynamics stage: the 8-DOF gear-pair model (paper Eqs. 10-15) and its response.

Modules: ``model`` (inputs, the reduced 7-DOF system, natural modes), ``discretize``
(Eq. 15 scaling, the pulse-aligned step grid, excitation tables), ``integrate`` (compiled
RK4 kernels), ``simulate`` (one speed, a batch of speeds, the solve_ivp reference),
``analysis`` (settling, periodicity, metrics, spectra), ``plots`` (figures),
``synthetic`` (a paper-sized pair for tests and benchmarks).
"""
