% Octave side of scripts/compare_riccati.py: times the control package's care() on every
% Riccati problem of a manifest, in one Octave process, so that Octave's start-up and
% `pkg load` are not part of the per-solve time.
%
%   compare_riccati(MANIFEST, RESULTS_JSON, REPEAT)
%
% MANIFEST: one problem a line, "PREFIX<TAB>n<TAB>m"; PREFIX.A, .B, .Q, .R hold the matrices
% as raw little-endian float64, column-major (written by compare_riccati.py). Binary rather
% than JSON because Octave 7's jsondecode rounds some 17-digit numbers by one ulp, and the
% point is to solve the very same matrices as rotorbeam and SciPy.
%
% Per problem: one untimed warm-up call of [X, L, G] = care(A, B, Q, R) (it loads the
% SLICOT .oct files), then REPEAT calls timed with tic/toc. X goes to PREFIX.X (same binary
% format); status, message, last warning and the times [s] go to RESULTS_JSON. An error of
% care() is caught and recorded with its message: a failure is a result, not a crash.

function compare_riccati(manifest_file, results_file, repeat)
  pkg load control
  lines = strsplit(strtrim(fileread(manifest_file)), "\n");
  results = cell(1, numel(lines));
  for i = 1:numel(lines)
    fields = strsplit(strtrim(lines{i}), "\t");
    results{i} = solve_one(fields{1}, str2double(fields{2}), str2double(fields{3}), repeat);
  end
  control = ver("control");
  report = struct("octave_version", OCTAVE_VERSION, "control_version", control.Version,
                  "repeat", repeat, "results", {results});
  fid = fopen(results_file, "w");
  fputs(fid, jsonencode(report));
  fclose(fid);
end

function result = solve_one(prefix, n, m, repeat)
  A = read_matrix([prefix ".A"], n, n);
  B = read_matrix([prefix ".B"], n, m);
  Q = read_matrix([prefix ".Q"], n, n);
  R = read_matrix([prefix ".R"], m, m);
  result = struct("prefix", prefix, "status", "ok", "message", "", "warning", "",
                  "seconds", [], "seconds_to_error", []);
  lastwarn("");
  start = tic;
  try
    [X, L, G] = care(A, B, Q, R);  % warm-up, untimed
    result.warning = lastwarn();
    seconds = zeros(1, repeat);
    for k = 1:repeat
      t0 = tic;
      [X, L, G] = care(A, B, Q, R);
      seconds(k) = toc(t0);
    end
    result.seconds = seconds;
    write_matrix([prefix ".X"], X);
  catch err
    result.status = "error";
    result.message = err.message;
    result.seconds_to_error = toc(start);
  end
end

function M = read_matrix(path, rows, cols)
  fid = fopen(path, "r");
  M = fread(fid, [rows, cols], "double", 0, "ieee-le");
  fclose(fid);
end

function write_matrix(path, M)
  fid = fopen(path, "w");
  fwrite(fid, M, "double", 0, "ieee-le");
  fclose(fid);
end
