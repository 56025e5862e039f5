% Restore: from a mid-work start, every unit out of place that no goal takes
% out goes back, attached and plugged (R10; the abort/restore plan of
% docs/replan.md). A unit not attached gets its dismantle and reassemble lists
% (lists.lp resumes them from where the start state says it stands); an
% attached unit that no goal works on and that is unplugged somewhere is
% plugged in again there.
%
% Reads:
%   unit(X), init_status(X,S), connects(X,K), init_plugged(X,K), involved(X), stays_off(X)
% Defines:
%   out_of_place(X)    unit X is not attached at the start
%   blocker(X)         (also) a unit out of place: it is dismantled and put back (lists.lp)
%   replug(X,K)        attached unit X, which no goal works on, is plugged into K again
%   step(plug(X,K))    (also) the plug of a replug (sites.lp gives its part, verb and place)

% Define
% a unit that stays off is left as it is (put-back: false)
out_of_place(X) :- unit(X), init_status(X,S), S != attached, not stays_off(X).
blocker(X) :- out_of_place(X).

replug(X,K) :- unit(X), connects(X,K), init_status(X,attached), not init_plugged(X,K),
               not involved(X).
step(plug(X,K)) :- replug(X,K).
