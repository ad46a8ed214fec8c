#!/usr/bin/python3
# fit_ref.py -- reference values of tests/test-fit.c (test_table_a1) and
# tests/tools/fit.sh: Eq. 11 of kumar-2014, nuc(w) = nuc_inf - (nuc_inf -
# nuc0)(3 w^-2 - 2 w^-3), is linear in (nuc0, nuc_inf); fitted here with
# numpy.linalg.lstsq (LAPACK gelsd, SVD -- not the QR of dgels that
# lib/fit.c uses) to the nuc column of Table A1 for w > 1.2 (the paper's fit
# range, Fig. 7), with the covariance s^2 (A^T A)^-1, s^2 = RSS/(n - 2).
# Run: /usr/bin/python3 tests/gen/fit_ref.py   (values pasted into the tests)
import numpy as np

w = np.array([1.3, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0, 4.5, 5.0, 10.0])
# kumar-2014 Table A1, nuc column, rows w = 1.3 ... 10
nuc = {
    "ISO": [0.6491, 0.6514, 0.6577, 0.6624, 0.6648, 0.6668, 0.6674, 0.6675, 0.6680, 0.6696],
    "UNI": [0.6440, 0.6463, 0.6525, 0.6576, 0.6605, 0.6625, 0.6634, 0.6644, 0.6647, 0.6662],
    "DEV": [0.6427, 0.6444, 0.6500, 0.6557, 0.6587, 0.6599, 0.6609, 0.6614, 0.6620, 0.6634],
}
t = 3 * w**-2 - 2 * w**-3
A = np.c_[t, 1 - t]  # columns: nuc0, nuc_inf
for mode, y in nuc.items():
    y = np.array(y)
    p, rss, rank, sv = np.linalg.lstsq(A, y, rcond=None)
    cov = rss[0] / (len(y) - 2) * np.linalg.inv(A.T @ A)
    print("%s nuc0 %.8f nuc_inf %.8f err %.8f %.8f" % (mode, p[0], p[1], *np.sqrt(np.diag(cov))))
