% Independent check of a quadtune-linearize report in GNU Octave (Debian: octave, octave-control):
%   octave-cli -q scripts/check-margins.m lin.json
% Builds each loop transfer L from its A, B, C, D and sample_time_s (0: continuous L(s); T > 0:
% discrete L(z)) and evaluates it at the reported gain crossover: |L| must be 1 and
% 180 deg + angle(L) the reported phase margin.
pkg load control
r = jsondecode(fileread(argv(){1}));
loops = r.loops;  if ~iscell(loops), loops = num2cell(loops); end
for k = 1:numel(loops)
  l = loops{k};  t = l.loop_transfer;
  L = ss(t.A, t.B, t.C, t.D, t.sample_time_s);   % sample time 0: continuous L(s)
  h = freqresp(L, l.gain_crossover_rad_s);       % at the reported gain crossover
  printf("%-5s |L| = %.6f, PM = %7.2f deg (reported %7.2f)\n", l.name, abs(h), ...
         mod(180 + angle(h) * 180 / pi + 180, 360) - 180, l.phase_margin_deg);
end
