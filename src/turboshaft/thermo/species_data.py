"""NASA 7-coefficient polynomials of the species in air and lean kerosene-combustion products.

cp/R = a1 + a2 T + a3 T^2 + a4 T^3 + a5 T^4,  h/(R T) = a1 + a2 T/2 + ... + a6/T,
s°/R = a1 ln T + a2 T + a3 T^2/2 + a4 T^3/3 + a5 T^4/4 + a7;
two ranges, 200-1000 K and 1000-6000 K.

Source: the NASA Glenn thermodynamic database (McBride, Gordon & Reno, "Coefficients for
calculating thermodynamic and transport properties of individual species", NASA TM-4513,
1993), in the 7-coefficient form distributed with the Shepherd Detonation Toolbox (Caltech,
shepherd.caltech.edu/EDL/PublicResources/sdt/thermo.html). Molar masses in kg/mol.
"""

# name: (molar mass [kg/mol], low-range a1..a7 (200-1000 K), high-range a1..a7 (1000-6000 K))
SPECIES = {
    "N2": (28.0134e-3,
           (3.53100528, -0.000123660987, -5.02999437e-07, 2.43530612e-09, -1.40881235e-12, -1046.97628, 2.96747468),
           (2.95257626, 0.00139690057, -4.92631691e-07, 7.86010367e-11, -4.60755321e-15, -923.948645, 5.87189252)),
    "O2": (31.9988e-3,
           (3.78245636, -0.00299673415, 9.847302e-06, -9.68129508e-09, 3.24372836e-12, -1063.94356, 3.65767573),
           (3.66096083, 0.000656365523, -1.41149485e-07, 2.05797658e-11, -1.29913248e-15, -1215.97725, 3.41536184)),
    "Ar": (39.948e-3,
           (2.5, 0.0, 0.0, 0.0, 0.0, -745.375, 4.37967491),
           (2.5, 0.0, 0.0, 0.0, 0.0, -745.375, 4.37967491)),
    "CO2": (44.0095e-3,
            (2.35677352, 0.00898459677, -7.12356269e-06, 2.45919022e-09, -1.43699548e-13, -48371.9697, 9.90105222),
            (4.63659493, 0.00274131991, -9.95828531e-07, 1.60373011e-10, -9.16103468e-15, -49024.9341, -1.93534855)),
    "H2O": (18.01528e-3,
            (4.19864056, -0.0020364341, 6.52040211e-06, -5.48797062e-09, 1.77197817e-12, -30293.7267, -0.849032208),
            (2.67703787, 0.00297318329, -7.7376969e-07, 9.44336689e-11, -4.26900959e-15, -29885.8938, 6.88255571)),
}

T_MID = 1000.0  # K, where the two ranges meet

#: Dry air, mole fractions of the U.S. Standard Atmosphere 1976 (NOAA-S/T 76-1562, Table 3),
#: N2, O2, Ar, CO2 (the trace rest, 3e-5, is left out and the four renormalized).
AIR_MOLE_FRACTIONS = {"N2": 0.78084, "O2": 0.209476, "Ar": 0.00934, "CO2": 0.000314}

#: Kerosene as C12H23 (H/C = 1.917), the usual surrogate of JP-5/Jet-A for product composition.
FUEL_C, FUEL_H = 12.0, 23.0
#: Lower heating value of the fuel: HVF = 18300 Btu/lbm, NASA TM-100991 Table A.1 (pdf p.55),
#: converted once here: 1 Btu/lbm = 2326.0 J/kg.
FUEL_LHV = 18300.0 * 2326.0  # J/kg

R_UNIVERSAL = 8.314462618  # J/(mol K), CODATA 2018
