% Action lists: what each part does, in order (seed 4.2 and 4.3; R6, R10).
% A part's list is its script steps, then (for a blocker that no goal takes
% out) its dismantle list, then its reassemble list.
%
% Reads:
%   goal(G,S), target(G,X), replacement(G,R), script_step(S,I,C,Role)
%   dismantle_step(X,I,C), reassemble_step(X,I,C), blocker(X), init_status(X,S), unit(X), spare(X),
%   stays_off(X) (a unit that is not put back: it has no reassemble list),
%   init_after(X,C) (a mid-work start: the last action done on X)
% Defines:
%   effect(C,S1,S2)    abstract action C turns status S1 into S2
%   unfix(C) / fix(C)  C takes a part off the structure / fixes it on
%   take(C) / put(C)   C picks a part up / sets it down (R7)
%   script_it(X,R,C)   the R-th script step on part X does C
%   it(X,L,R,C)        the R-th action of list L of part X is C (L: 1 script, 2 dismantle, 3 reassemble)
%   taken_out(X)       a goal's script leaves unit X not attached: it is not put back
%   all(X,N,L,C)       the N-th action of part X's whole list is C, from list L
%   resume(X,B)        part X starts from the B-th action of its list (the start state says
%                      the ones before are done)
%   has_work(X)        part X has an action still to do
%   seq(X,N,L,C)       the N-th action of part X is C, from list L, and is still to do
%   state(X,N,S)       part X has status S after its N-th action (N = B-1: at the start)
%   part_last(X,N)     the last action of part X still to do is its N-th
%   final(X,S)         part X ends in status S
%   carry(S1,S2)       step S1 picks the part up and step S2, by the same arm, sets it down
%   involved(X)        part X has work to do

% Define
effect(detach,attached,loose).   effect(remove,attached,loose).
effect(stow,loose,stowed).       effect(unstow,stowed,loose).
effect(attach,loose,attached).   effect(replace,loose,attached).
effect(adjust_in,attached,attached). effect(adjust_out,attached,attached).
unfix(detach). unfix(remove).
fix(attach).   fix(replace).
take(detach).  take(remove). take(unstow).
put(stow).     put(attach).  put(replace).

% the script list: each part's own steps, renumbered 1, 2, ...
item(X,I,C) :- goal(G,S), target(G,X),      script_step(S,I,C,target).
item(X,I,C) :- goal(G,S), replacement(G,X), script_step(S,I,C,replacement).
script_it(X,R,C) :- item(X,I,C), R = #count{ I2 : item(X,I2,_), I2 <= I }.

% a target whose script leaves it loose or stowed is taken out
taken_out(X) :- target(_,X), script_it(X,R,C), not script_it(X,R+1,_), effect(C,_,S), S != attached.

it(X,1,R,C) :- script_it(X,R,C).
it(X,2,I,C) :- blocker(X), not taken_out(X), dismantle_step(X,I,C).
it(X,3,I,C) :- blocker(X), not taken_out(X), not stays_off(X), reassemble_step(X,I,C).

all(X,N,L,C) :- it(X,L,R,C), B = #count{ L2,R2 : it(X,L2,R2,_), L2 < L }, N = R + B.
involved(X) :- all(X,_,_,_).

% a start in mid-work: a part whose last action done is known (init_after)
% resumes just after the first action of its list that is that action and
% leaves the status the part is in; otherwise a part not in its usual status
% has done the head of its list, which resumes at its first action that needs
% the status it is in
usual(X,attached) :- unit(X).
usual(X,stowed)   :- spare(X).
needs_status(C,S) :- effect(C,S,_).
after_at(X,N) :- involved(X), init_after(X,C0), init_status(X,S),
                 N = #min{ N2+1 : all(X,N2,_,C0), effect(C0,_,S) }, N != #sup.
resume(X,N) :- after_at(X,N).
resume(X,1) :- involved(X), init_status(X,S), usual(X,S), not after_at(X,_).
resume(X,N) :- involved(X), init_status(X,S), not usual(X,S), not after_at(X,_),
               N = #min{ N2 : all(X,N2,_,C), needs_status(C,S) }, N != #sup.
seq(X,N,L,C) :- all(X,N,L,C), resume(X,B), N >= B.
part_last(X,N) :- seq(X,N,_,_), not seq(X,N+1,_,_).
has_work(X) :- seq(X,_,_,_).

state(X,B-1,S) :- resume(X,B), init_status(X,S).
state(X,N,S2) :- seq(X,N,_,C), state(X,N-1,S1), effect(C,S1,S2).
final(X,S) :- part_last(X,N), state(X,N,S).
final(X,S) :- involved(X), init_status(X,S), not has_work(X).

carry(act(X,N),act(X,N+1)) :- seq(X,N,L,C1), seq(X,N+1,L,C2), take(C1), put(C2).

% Test
% every action in the status it needs (R6)
:- seq(X,N,_,C), state(X,N-1,S), not effect(C,S,_).
% a dismantled unit ends attached again, unless it stays off (R10)
:- blocker(X), not taken_out(X), not stays_off(X), not final(X,attached).
% a part is taken off and fixed on at most once per plan
:- involved(X), #count{ N : seq(X,N,_,C), unfix(C) } > 1.
:- involved(X), #count{ N : seq(X,N,_,C), fix(C) } > 1.
