% The time-stepped two-arm schedule: when each arm starts each job (R1, R6, R9).
% Formulation: tick by tick in `step(t)` parts, so that a fixed horizon grounds
% step(0..h) at once and the incremental horizon grounds one tick per shot.
% A job that is not a move starts at tick t and runs for dur(J,D) ticks; moves
% are implicit (moves.lp) and tool changes are jobs like any other (tools.lp).
%
% Reads:
%   step(S), job(J), dur(J,D), allowed(A,S), prec(S1,S2), arm(A,I), earliest(S,E),
%   tail(S,L), ceiling(H) (only when every tick up to H is grounded at once)
% Defines:
%   until(S,U)         step S starts by tick U to end by the ceiling H (#sup: no ceiling)
%   start(A,J,t)       arm A starts job J at tick t (the plan)
%   run(A,J,t)         arm A is running job J during tick t
%   busy(A,t)          arm A runs some job during tick t
%   begun(S,t)         step S started at or before tick t
%   done(S,t)          step S has ended by tick t

% Define
from(S,E) :- earliest(S,E).
from(S,0) :- step(S), not earliest(S,_).
% With the ceiling known, the starts too late to end by it are never grounded
% (the incremental formulation has no ceiling: endstate.lp cuts them per horizon).
until(S,H-L) :- ceiling(H), tail(S,L).
until(S,#sup) :- step(S), ceiling(_), not tail(S,_).
until(S,#sup) :- step(S), not ceiling(_).

#program step(t).

% Generate
{ start(A,S,t) : allowed(A,S) } 1 :-
    step(S), from(S,E), until(S,U), E <= t, t <= U, not begun(S,t-1).

% Define
run(A,J,t)  :- start(A,J,t-I), dur(J,D), I = 0..D-1.
busy(A,t)   :- run(A,_,t).
begun(S,t)  :- start(_,S,t).
begun(S,t)  :- begun(S,t-1).
done(S,t)   :- start(_,S,t-D), dur(S,D), step(S).
done(S,t)   :- done(S,t-1).

% Test
% R1: one job at a time per arm
:- arm(A,_), #count{ J : run(A,J,t) } > 1.
% R5, R6, R8: a step starts only when everything it follows has ended
:- start(_,S,t), prec(S0,S), not done(S0,t).
