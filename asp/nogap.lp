% No gap (dominance): before the horizon, no tick passes with both arms idle.
% A plan with such a tick shifts everything after it one tick earlier, all at
% once: every timing between primitives stays the same, so the plan stays
% valid with the same arms, moves and tool changes and a makespan no larger.
% So this cuts no optimum; it only spares the solver plans that waste time.
%
% Reads:
%   query(t), run(A,J,t), move_before(A,t), move_ticks(M)
% Defines:
%   move_cover(T,t)    tick T is taken by a move before a job starting at t

#program step(t).

% Define
move_cover(T,t) :- move_before(_,t), move_ticks(M), T = t-M..t-1.

% Test
:- query(t), T = 0..t-1, #count{ A,J : run(A,J,T) ; T2 : move_cover(T,T2) } = 0.
