-- Documentation of the regression module: the source of help(regression) and of the man page's REGRESSION section.
return {
  name = "regression",
  summary = "maps from a few parameters to many outputs: linear (V = A P), polynomial, ridge; leave-one-out",
  text = [[
regression.fit(P, Y) learns how d outputs (the flattened coordinates of a lattice's control vertices) depend
on k parameters (length, widths, angles) from n samples: the first paper's V_r = A P, one linear map with an
intercept per coordinate, fitted by least squares.

Method. The parameters are standardised, z_j = (p_j - center_j) / scale_j (the samples' mean and standard
deviation), and expanded into m terms: z itself for kind "linear" and "ridge", the monomials of total
degree 1..degree for "poly" (every product of parameters, or with interactions = false the powers of each
parameter alone). The coefficients B of the centred terms minimise |Yc - Tc B|^2 + lambda |B|^2 (lambda = 0
but for ridge; the intercept is never penalised), by one singular value decomposition of the centred terms
(LAPACKE dgesvd). Singular values below rcond (1e-10) times the largest are dropped: a singular design (a
constant parameter, one that is a combination of others, fewer samples than terms) gets the minimum-norm
least-squares solution, and a warning says so.

Leave-one-out. The prediction of sample i by the fit on the other n - 1 samples is computed in closed form
from the hat matrix H = 1/n 1 1' + U diag(s^2 / (s^2 + lambda)) U' (Tc = U S V'): the leave-one-out
residual is r_i / (1 - h_ii), no refits. For least squares this equals refitting with each subset's own
standardisation; for ridge, refitting with the full standardisation held fixed (pass center and scale).
When 1 - h_ii < 1e-8 (sample i alone determines part of the fit: with n = k + 1 samples every one does),
that sample is refitted explicitly and a warning says how many were. lambda = "loo" picks lambda from the
grid n 10^(-6 + 9 i / 40), i = 0..40, by the least leave-one-out mean squared error over all outputs; the
leave-one-out errors of the chosen lambda are then somewhat optimistic.

Warnings. A fit that is done but may not mean what it seems (n <= number of terms + 1, a singular design, a
constant parameter, lambda at the edge of its grid, leave-one-out by refits) adds a sentence to reg.warnings,
saying what was done; each is also written once to stderr as "regression.fit: warning: ...", unless
quiet = true. Fewer samples than parameters + 1 is an error, not a warning.

Units: the coefficients in original units are per unit of each parameter (mm per mm, mm per degree).]],
  entries = {
    {name = "regression.fit", usage = "regression.fit(P, Y [, opts]) -> reg",
     text = [[
P: n rows of k parameters, each a list {p_1, ..., p_k} or, with opts.names, a table keyed by name
({length = 82.1, head_width = 13.4, ...}; other keys are ignored, so a dataset's params tables can be
passed as they are). Y: n rows of d outputs, each a list of numbers or a list of points {x, y, z}
(flattened as x1 y1 z1 x2 ...). Options:
  kind = "linear"     "poly" or "ridge"
  degree = 1          poly: 2 by default; ridge may have a degree too
  interactions = true poly: every product of parameters up to degree; false: powers of each alone
  lambda = "loo"      ridge: a number >= 0 (in the units of the standardised terms) or "loo"
  rcond = 1e-10       singular values below rcond times the largest are dropped
  names = {...}       the k parameter names, in order (then P's rows may be keyed by name)
  center, scale       k numbers each: standardise with these instead of the samples' mean and sd
  quiet = false       true: do not write the warnings to stderr (they stay in reg.warnings)
Raises on misuse, naming the sample and parameter: a missing, non-numeric or non-finite value, rows of
different lengths, fewer samples than parameters + 1, an unknown option, lambda without kind "ridge".]]},
    {name = "reg:predict", usage = "reg:predict(p) -> {y_1, ..., y_d}",
     text = [[
The outputs for one parameter vector: a list of k numbers in the order of the fit, or a table keyed by the
names of the fit. Raises on an unknown name ("unknown parameter 'x' (the regression was fitted on ...)"), a
missing one, a non-finite value.]]},
    {name = "reg:coefficients", usage = "reg:coefficients([{standardised = false}]) -> {terms =, values =, standardised =, center =, scale =}",
     text = [[
The fitted map. terms names the rows ("1" for the intercept, "length", "length^2", "length*head_width";
p1, p2, ... without names); values has one row of d numbers per term. Degree 1 gives, by default, the
coefficients in the original units: y = values[1] + sum_j values[j + 1] p_j (the paper's A, one row per
parameter). standardised = true (always for degree > 1) gives the polynomial in the standardised
parameters z_j = (p_j - center[j]) / scale[j] with uncentred terms.]]},
    {name = "reg:loo", usage = "reg:loo() -> {predictions =, errors =, hat =, mse =, fit_mse =, refits =} | nil, message",
     text = [[
Leave-one-out, in closed form: predictions[i] (d numbers) is the prediction of sample i by the fit on the
other samples, errors[i] = predictions[i] - Y[i], hat[i] = h_ii, mse the mean over n d of the squared
errors, fit_mse the same of the training residuals, refits the number of samples that needed an explicit
refit. A restored regression has no training samples: nil and a message.]]},
    {name = "reg:info", usage = "reg:info() -> {kind, degree, interactions, lambda, rank, samples, parameters, outputs, terms, fit_mse, loo_mse, names}",
     text = [[What the regression is: lambda is the one used (the chosen one for lambda = "loo"), rank that of the centred terms.]]},
    {name = "reg:state", usage = "reg:state() -> table",
     text = [[
Everything needed to predict, as plain numbers and strings: {version = 1, kind, degree, interactions,
lambda, names, center, scale, polynomial}, polynomial being the (m + 1) rows of reg:coefficients{standardised
= true}. regression.restore rebuilds the map from it; model files store it.]]},
    {name = "regression.restore", usage = "regression.restore(state) -> reg",
     text = [[The regression of reg:state(), without training samples (no leave-one-out). Raises on a state of another version or of the wrong shape, or with a number that is not finite ("field 'polynomial': row 1, item 1 must be a finite number, got nan").]]},
    {name = "reg:close", usage = "reg:close()", text = [[Frees the regression now; using it afterwards raises "attempt to use a closed regression".]]},
    {name = "reg.warnings", usage = "reg.warnings -> {message, ...}",
     text = [[The warnings of the fit, in order (empty when there were none).]]},
    {name = "reg.names", usage = "reg.names -> {name, ...} | nil", text = [[The parameter names of the fit, or nil.]]},
  },
}
