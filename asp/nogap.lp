% No gap (dominance): no tick before the makespan passes with every arm idle.
% A plan with such a tick shifts everything after it one tick earlier, all at
% once: every timing between primitives stays the same, so the plan stays
% valid with the same arms, moves and tool changes and a makespan no larger.
% So this cuts no optimum; it only spares the solver plans that waste time.
%
% Reads:
%   query(t), run(A,J,t), move_len(A,t,M), late(T) (makespan.lp)
% Defines:
%   move_cover(T,t)    tick T is taken by a move before a job starting at t
%   idle(T)            no arm runs or moves in tick T (fixed horizon only)

% Switch: what the horizon being solved is
% - value '1': the makespan itself (the incremental formulation): no idle tick before it
% - value '0': a bound on the makespan (the fixed formulation): no idle tick before
%   the last job, checked in the horizon(h) part
#const horizon_is_makespan = 1.

#program step(t).

% Define
move_cover(T,t) :- move_len(_,t,M), T = t-M..t-1.

% Test
:- horizon_is_makespan = 1, query(t), T = 0..t-1,
   #count{ A,J : run(A,J,T) ; T2 : move_cover(T,T2) } = 0.

#program horizon(h).

% Define
idle(T) :- T = 0..h-1, #count{ A,J : run(A,J,T) ; T2 : move_cover(T,T2) } = 0.

% Test
:- idle(T), late(T+1).
