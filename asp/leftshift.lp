% Left shift: only semi-active schedules, where no job could start one tick
% earlier with everything else unchanged. Shifting such a job earlier keeps
% every arm's sequence, hence its moves, tool changes and arm choices, and
% never delays the end: every plan shifts into one of these with the same or
% better objectives, so this cuts no optimum. It only spares the solver the
% variants of a plan that differ in where an arm idles.
%
% Reads:
%   start(A,J,t), step(S), from(S,E), busy(A,t), move_before(A,t), move_ticks(M), prec(S0,S),
%   done(S,t), place_of(J,P), occupies(A,P,t), step_part(S,X), working(A,X,t), in_use(A,K,t)
% Defines:
%   blocked(A,J,t)     job J of arm A could not have started at t-1 instead of t

% Loaded only on request (SolveOptions.leftshift): measured slower than
% without it, see docs/benchmarks.md. In serial mode with moves longer than
% one tick it stays off: a move's clash with the other arm is known only
% ticks later.
shifting :- serial = 0.
shifting :- serial = 1, move_ticks(1).

#program step(t).

% Define
blocked(A,J,t) :- start(A,J,t), busy(A,t-1).
blocked(A,J,t) :- start(A,J,t), move_before(A,t), move_ticks(M), t-1 < M.
blocked(A,J,t) :- start(A,J,t), move_before(A,t), move_ticks(M), busy(A,t-1-M).
blocked(A,S,t) :- start(A,S,t), prec(S0,S), not done(S0,t-1).
blocked(A,J,t) :- start(A,J,t), place_of(J,P), occupies(B,P,t-1), B != A.
blocked(A,S,t) :- start(A,S,t), step_part(S,X), working(B,X,t-1), B != A.
blocked(A,acq(K),t) :- start(A,acq(K),t), in_use(B,K,t-1), B != A.
% serial mode: another arm runs, or moves, at the tick the job (or its move) would take
blocked(A,J,t) :- serial = 1, start(A,J,t), run(B,_,t-1), B != A.
blocked(A,J,t) :- serial = 1, start(A,J,t), move_before(B,t), B != A.
blocked(A,J,t) :- serial = 1, start(A,J,t), move_before(A,t), run(B,_,t-2), B != A.
blocked(A,J,t) :- serial = 1, start(A,J,t), move_before(A,t), move_before(B,t-1), B != A.

% Test
:- shifting, start(A,S,t), step(S), from(S,E), t > E, not blocked(A,S,t).
:- shifting, start(A,J,t), not step(J), t > 0, not blocked(A,J,t).
