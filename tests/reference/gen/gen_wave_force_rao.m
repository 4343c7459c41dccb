function gen_wave_force_rao()
% Reference values of MSS's first-order Froude-Krylov wave loads on a submerged
% prolate spheroid (LIBRARY/environment/spheroidRAO.m, waveForceRAO.m, dated
% 2025-11-12 and 2024-07-15; unchanged in MSS's newer revisions), written by
% fathom's own driver. MSS code runs unmodified. (spheroidRAO is called with its
% fifth argument, verbose = false: with four it stops at `if verbose`, because it
% defaults verbose only when nargin < 4.)
%
%   MSS_ROOT=<MSS checkout> octave-cli --eval gen_wave_force_rao
%
% Writes, beside this folder:
%   spheroid_rao.csv          vessel = spheroidRAO([], a, b, zn) for three spheroids:
%                             the signed table Re{dof}(i, j) (amp = |Re|, phase 0)
%                             at every 9th frequency and all 36 headings;
%   wave_force_rao_params.csv per case: the spheroid, the RAO table's frequency cut
%                             (maxFreq, 0 = none, as exWaveForceRAO.m trims it), g,
%                             and each component's Omega(i), mu(j), Amp(i, j) and the
%                             random phase that waveForceRAO draws with
%                             rng(12345, "twister") (re-created after the call and
%                             checked), so that a port needs no Octave RNG;
%   wave_force_rao.csv        per case and time step: t, U, psi, beta_wave and MSS's
%                             [tau_wave1, waveElevation] = waveForceRAO(...).
root = getenv('MSS_ROOT');
if isempty(root), error('Set MSS_ROOT to an MSS checkout'); end
addpath(fullfile(root, 'LIBRARY/environment'));
outdir = fileparts(fileparts(mfilename('fullpath')));

% spheroid tables: a b zn
S = [0.8   0.095  3      % REMUS 100 (L 1.6 m, D 0.19 m) at 3 m
     2.65  0.21   5      % NPS AUV II (L 5.3 m, D 0.42 m) at 5 m
     2     1      5];    % MSS's own example
rows_out = [];
for c = 1:rows(S)
  v = spheroidRAO([], S(c, 1), S(c, 2), S(c, 3), false);
  for i = 1:9:numel(v.forceRAO.w)
    for j = 1:numel(v.headings)
      re = zeros(1, 6); am = zeros(1, 6);
      for dof = 1:6
        re(dof) = v.forceRAO.Re{dof}(i, j);
        am(dof) = v.forceRAO.amp{dof}(i, j);
      end
      if any(am ~= abs(re)), error('amp is not |Re|'); end
      rows_out = [rows_out; c, S(c, :), i, j, v.forceRAO.w(i), v.headings(j), re];
    end
  end
end
write_csv(fullfile(outdir, 'spheroid_rao.csv'), ...
  {'case', 'a', 'b', 'zn', 'i', 'j', 'w', 'heading', ...
   'Re_1', 'Re_2', 'Re_3', 'Re_4', 'Re_5', 'Re_6'}, rows_out);

% wave-load cases: a b zn maxFreq seed spec Hs w0 gamma Nw spread Nmu U psi0 psi_rate beta_wave
%   spec 1 'Modified PM', 2 'JONSWAP', 3 'Torsethaugen'
C = [0.8  0.095 3 0 201 2 1.5 0.80 3.3 100 0  1 1.5  0.3  0.02  pi/4
     2.65 0.21  5 3 202 1 2.0 0.70 0    60  1 12 2.0 -1.0  0.05  pi
     2    1     5 0 203 3 3.0 0.60 0    80  1  8 0.0  2.0  0     -pi/3];
names = {'Modified PM', 'JONSWAP', 'Torsethaugen'};
P = []; D = [];
for c = 1:rows(C)
  a = C(c, 1); b = C(c, 2); zn = C(c, 3); maxFreq = C(c, 4);
  spec = C(c, 6); Hs = C(c, 7); w0 = C(c, 8); gam = C(c, 9);
  Nw = C(c, 10); spread = C(c, 11); Nmu = C(c, 12);
  vessel = spheroidRAO([], a, b, zn, false);
  vessel.main.g = 9.81;
  if maxFreq > 0            % as exWaveForceRAO.m trims the table
    k = find(vessel.forceRAO.w > maxFreq, 1) - 1;
    vessel.forceRAO.w = vessel.forceRAO.w(1:k);
    for dof = 1:6
      vessel.forceRAO.amp{dof} = vessel.forceRAO.amp{dof}(1:k, :, :);
      vessel.forceRAO.phase{dof} = vessel.forceRAO.phase{dof}(1:k, :, :);
    end
  end
  if spec == 2, par = [Hs w0 gam]; else, par = [Hs w0]; end
  rand('state', C(c, 5));
  wMax = vessel.forceRAO.w(end);
  if spread
    evalc('[S_M, Omega, Amp, ~, ~, mu] = waveDirectionalSpectrum(names{spec}, par, Nw, wMax, true, Nmu);');
  else
    evalc('[S_M, Omega, Amp, ~, ~, mu] = waveDirectionalSpectrum(names{spec}, par, Nw, wMax, false);');
  end
  clear waveForceRAO;       % its persistent tables and phases
  ts = 0:0.5:100;
  for n = 1:numel(ts)
    t = ts(n); U = C(c, 13); psi = C(c, 14) + C(c, 15) * t; beta = C(c, 16);
    [tau, eta] = waveForceRAO(t, S_M, Amp, Omega, mu, vessel, U, psi, beta, Nw);
    D = [D; c, t, U, psi, beta, tau(:)', eta];
  end
  % the phases waveForceRAO drew at its first call, re-created
  rng(12345, "twister");
  phases = 2 * pi * rand(Nw, numel(mu));
  Amp = Amp .* ones(Nw, numel(mu));
  for i = 1:Nw
    for j = 1:numel(mu)
      P = [P; c, a, b, zn, maxFreq, 9.81, i, j, Omega(i), mu(j), Amp(i, j), phases(i, j)];
    end
  end
  % check: the re-created phases give MSS's elevation at the first step
  n = 1; U = C(c, 13); psi = C(c, 14); beta = C(c, 16);
  br = mod(beta - psi + mu(:)', 2 * pi);
  We = abs(Omega - (Omega .^ 2 / 9.81) * U .* cos(br));
  eta0 = sum(sum(Amp .* cos(We * ts(1) + phases), 2), 1);
  row = find(D(:, 1) == c, 1);
  if abs(eta0 - D(row, end)) > 1e-12 * max(1, abs(eta0))
    error('case %d: the re-created phases do not give MSS''s elevation', c);
  end
end
write_csv(fullfile(outdir, 'wave_force_rao_params.csv'), ...
  {'case', 'a', 'b', 'zn', 'maxFreq', 'g', 'i', 'j', 'Omega', 'mu', 'Amp', 'phase'}, P);
write_csv(fullfile(outdir, 'wave_force_rao.csv'), ...
  {'case', 't', 'U', 'psi', 'beta_wave', 'tau_1', 'tau_2', 'tau_3', 'tau_4', 'tau_5', ...
   'tau_6', 'waveElevation'}, D);
printf('spheroid_rao.csv: %d rows; wave_force_rao.csv: %d rows, %d components\n', ...
  rows(rows_out), rows(D), rows(P));
end

function write_csv(fname, names, data)
% One header row, then the rows printed with %.17g (each double reads back exactly).
if any(~isfinite(data(:))) || ~isreal(data), error('%s: non-finite value', fname); end
fid = fopen(fname, 'w');
if fid < 0, error('cannot open %s', fname); end
fprintf(fid, '%s', names{1});
fprintf(fid, ',%s', names{2:end});
fprintf(fid, '\n');
fprintf(fid, [repmat('%.17g,', 1, columns(data) - 1), '%.17g\n'], data.');
fclose(fid);
end
