% eval_npsauv.m: MSS npsauv.m over every row of a fathom eval input file, timed, for the
% side-by-side of docs/PERFORMANCE.md ("fathom eval against MSS").
%
%   octave --no-gui -q bench/octave/eval_npsauv.m MSS_DIR ROWS.csv [OUT.csv]
%
% MSS_DIR is an extracted copy of cybergalactic/MSS (outside this repository); ROWS.csv has
% the columns of tests/reference/npsauv_xdot.csv up to w_c (17 states, 5 commands, Vc,
% betaVc, w_c). Prints the rows and the seconds for reading, evaluating and writing.
args = argv();
addpath(genpath(args{1}));
t0 = tic;
D = dlmread(args{2}, ',', 1, 0);
t_read = toc(t0);
n = rows(D);
X = zeros(n, 17);
t1 = tic;
for i = 1:n
  X(i, :) = npsauv(D(i, 1:17)', D(i, 18:22)', D(i, 23), D(i, 24), D(i, 25))';
end
t_eval = toc(t1);
t_write = 0;
if numel(args) >= 3
  t2 = tic;
  dlmwrite(args{3}, X, 'precision', 17);
  t_write = toc(t2);
end
printf("%d rows: read %.3f s, npsauv %.3f s (%.2f us per row), write %.3f s\n", ...
       n, t_read, t_eval, 1e6 * t_eval / n, t_write);
