% Places and implicit moves: an arm works only where it is, and getting there
% takes a move (R3). Moves are not chosen: whenever an arm's next job is at
% another place than its last one, a move fills the ticks just before that
% job, which the arm must spend idle. (Placing the move last loses nothing: a
% move interacts with nothing but its own arm, and with the other arm only in
% serial mode, where it can always be delayed to its job.) The move lasts
% move_ticks within a site and the travel between two sites (R11, travel.lp).
%
% Reads:
%   init_at(A,P), start(A,J,t), place_of(J,P), busy(A,t), move_ticks(M), varied,
%   site_of(P,S), gap(S1,S2,D), travel_ticks(D)
% Defines:
%   last(A,P,t)        the last job arm A started before tick t was at P (or it started at P)
%   move_before(A,t)   arm A moves before its job starting at t
%   move_len(A,t,M)    that move lasts M ticks, the M ticks just before t

% Define
last(A,P,0) :- init_at(A,P).

#program step(t).

% Define
started(A,t) :- start(A,_,t).
last(A,P,t) :- start(A,J,t-1), place_of(J,P).
last(A,P,t) :- last(A,P,t-1), not started(A,t-1).
% an arm is at one place (last/3 holds for one P per arm and tick), so "its last
% place is not P" needs no rule per other place: grounding stays linear in places
move_to(A,P,t) :- start(A,J,t), place_of(J,P), not last(A,P,t).
move_before(A,t) :- move_to(A,_,t).

% every move lasts move_ticks unless sites or travel say otherwise
move_len(A,t,M) :- move_before(A,t), move_ticks(M), not varied.
% else by the sites of the two ends, joined on sites (few), not on pairs of places
last_site(A,S,t) :- last(A,P,t), site_of(P,S), varied.
near(A,t) :- move_to(A,P,t), site_of(P,S), last_site(A,S,t).
paired(A,t,D) :- move_to(A,P,t), site_of(P,S2), last_site(A,S1,t), gap(S1,S2,D).
move_len(A,t,M) :- near(A,t), move_ticks(M).
move_len(A,t,D) :- paired(A,t,D).
move_len(A,t,D) :- move_before(A,t), varied, not near(A,t), not paired(A,t,_), travel_ticks(D).

% Test
% R3, R11: the move needs its ticks idle, after the start of the plan
:- move_len(A,t,M), t < M.
:- move_len(A,t,M), busy(A,t-I), I = 1..M.
