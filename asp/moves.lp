% Places and implicit moves: an arm works only where it is, and getting there
% takes a move (R3). Moves are not chosen: whenever an arm's next job is at
% another place than its last one, a move fills the move_ticks(M) ticks just
% before that job, which the arm must spend idle. (Placing the move last loses
% nothing: a move interacts with nothing but its own arm, and with the other
% arm only in serial mode, where it can always be delayed to its job.)
%
% Reads:
%   init_at(A,P), start(A,J,t), place_of(J,P), busy(A,t), move_ticks(M)
% Defines:
%   last(A,P,t)        the last job arm A started before tick t was at P (or it started at P)
%   move_before(A,t)   arm A moves during the M ticks before its job starting at t

% Define
last(A,P,0) :- init_at(A,P).

#program step(t).

% Define
started(A,t) :- start(A,_,t).
last(A,P,t) :- start(A,J,t-1), place_of(J,P).
last(A,P,t) :- last(A,P,t-1), not started(A,t-1).
% an arm is at one place (last/3 holds for one P per arm and tick), so "its last
% place is not P" needs no rule per other place: grounding stays linear in places
move_before(A,t) :- start(A,J,t), place_of(J,P), not last(A,P,t).

% Test
% R3: the move needs M idle ticks, after the start of the plan
:- move_before(A,t), move_ticks(M), t < M.
:- move_before(A,t), move_ticks(M), busy(A,t-I), I = 1..M.
